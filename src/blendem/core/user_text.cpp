#include "blendem/core/user_text.hpp"

#include <cstdio>

namespace blendem {
namespace {

// The length of the UTF-8 sequence that starts at text[i], or 0 when the
// bytes there are not one (overlong forms and surrogates included).
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  std::size_t n = 0;
  unsigned min = 0, code = 0;
  if (b >= 0xC2 && b <= 0xDF)
    n = 2, min = 0x80, code = b & 0x1F;
  else if (b >= 0xE0 && b <= 0xEF)
    n = 3, min = 0x800, code = b & 0x0F;
  else if (b >= 0xF0 && b <= 0xF4)
    n = 4, min = 0x10000, code = b & 0x07;
  else
    return 0;
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(i + k) & 0x3F);
  }
  if (code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return n;
}

struct Shown {
  std::string text;       // what a message shows
  std::size_t total = 0;  // characters in the whole text
  bool cut = false;
};

Shown show(std::string_view text) {
  Shown s;
  std::size_t shown = 0;
  for (std::size_t i = 0; i < text.size(); ++s.total) {
    const unsigned char b = static_cast<unsigned char>(text[i]);
    std::size_t n = b < 0x80 ? 1 : utf8_length(text, i);
    const bool escape = n == 0 || b < 0x20 || b == 0x7F;
    if (n == 0) n = 1;
    if (shown < kQuotedCharacters) {
      if (escape) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned>(b));
        s.text += hex;
      } else {
        s.text.append(text.substr(i, n));
      }
      ++shown;
    }
    i += n;
  }
  s.cut = s.total > shown;
  return s;
}

std::string in_all(const Shown& s) { return " (" + std::to_string(s.total) + " characters in all)"; }

}  // namespace

std::string shortened(std::string_view text) {
  const Shown s = show(text);
  return s.cut ? s.text + "…" + in_all(s) : s.text;
}

std::string in_quotes(std::string_view text) {
  const Shown s = show(text);
  return s.cut ? "'" + s.text + "…'" + in_all(s) : "'" + s.text + "'";
}

std::string run_name_problem(std::string_view name) {
  if (name.empty()) return "is empty; a run needs a name (it names the folder out/NAME)";
  if (name.size() > kMaxRunNameLength)
    return "is " + std::to_string(name.size()) + " characters long; a run's name has at most " +
           std::to_string(kMaxRunNameLength) + " (it names the folder out/NAME)";
  if (name.front() == '.' || name.front() == '-')
    return in_quotes(name) + " starts with '" + std::string(1, name.front()) +
           "'; a run's name is a plain folder name of A-Z a-z 0-9 . _ - + that starts with a letter, digit, _ or +";
  for (char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-' || c == '+';
    if (!ok)
      return in_quotes(name) + " holds " + in_quotes(std::string_view(&c, 1)) +
             "; a run's name is a plain folder name of A-Z a-z 0-9 . _ - + (it names the folder out/NAME)";
  }
  return "";
}

}  // namespace blendem

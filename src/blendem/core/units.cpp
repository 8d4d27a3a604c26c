#include "blendem/core/units.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "blendem/core/constants.hpp"
#include "blendem/core/user_text.hpp"

namespace blendem {
namespace {

struct UnitSymbol {
  std::string_view name;
  double factor;
  Dimension dimension;
};

constexpr UnitSymbol kUnits[] = {
    {"m", 1, dim::length},         {"mm", 1e-3, dim::length},    {"cm", 1e-2, dim::length},
    {"um", 1e-6, dim::length},     {"µm", 1e-6, dim::length},    {"km", 1e3, dim::length},
    {"kg", 1, dim::mass},          {"g", 1e-3, dim::mass},       {"mg", 1e-6, dim::mass},
    {"s", 1, dim::time},           {"ms", 1e-3, dim::time},      {"us", 1e-6, dim::time},
    {"µs", 1e-6, dim::time},       {"min", 60, dim::time},       {"h", 3600, dim::time},
    {"N", 1, dim::force},          {"mN", 1e-3, dim::force},     {"kN", 1e3, dim::force},
    {"J", 1, {1, 2, -2, 0}},       {"W", 1, {1, 2, -3, 0}},      {"Pa", 1, {1, -1, -2, 0}},
    {"kPa", 1e3, {1, -1, -2, 0}},  {"MPa", 1e6, {1, -1, -2, 0}}, {"GPa", 1e9, {1, -1, -2, 0}},
    {"rad", 1, dim::angle},        {"deg", kPi / 180, dim::angle}, {"Hz", 1, {0, 0, -1, 0}},
    {"rpm", 2 * kPi / 60, dim::angular_velocity},
};

constexpr int kMaxUnitPower = 12;

Dimension scaled(Dimension d, int p) { return {d.mass * p, d.length * p, d.time * p, d.angle * p}; }
Dimension added(Dimension a, Dimension b) {
  return {a.mass + b.mass, a.length + b.length, a.time + b.time, a.angle + b.angle};
}

// One factor: a symbol with an optional integer power ("m3", "m^3", "s-1").
bool parse_factor(std::string_view text, double& factor, Dimension& d, std::string& error) {
  std::size_t end = 0;
  while (end < text.size() && !(std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '^' ||
                                text[end] == '-'))
    ++end;
  std::string_view symbol = text.substr(0, end);
  std::string_view power_text = text.substr(end);
  if (!power_text.empty() && power_text.front() == '^') power_text.remove_prefix(1);
  int power = 1;
  if (!power_text.empty()) {
    auto [ptr, ec] = std::from_chars(power_text.data(), power_text.data() + power_text.size(), power);
    if (ec != std::errc() || ptr != power_text.data() + power_text.size()) {
      error = "bad power in unit " + in_quotes(text);
      return false;
    }
    // No physical unit needs more; larger powers would overflow the dimension's exponents.
    if (power < -kMaxUnitPower || power > kMaxUnitPower) {
      error = "power " + std::to_string(power) + " in unit " + in_quotes(text) + " is beyond ±" +
              std::to_string(kMaxUnitPower);
      return false;
    }
  }
  if (symbol == "1" || (symbol.empty() && power_text == "1")) {
    factor = 1;
    d = dim::none;
    return true;
  }
  for (const UnitSymbol& u : kUnits) {
    if (u.name == symbol) {
      factor = std::pow(u.factor, power);
      d = scaled(u.dimension, power);
      return true;
    }
  }
  error = "unknown unit " + in_quotes(symbol);
  return false;
}

}  // namespace

std::string to_string(Dimension d) {
  if (d == dim::none) return "dimensionless";
  std::string out;
  auto part = [&](const char* name, int p) {
    if (p == 0) return;
    if (!out.empty()) out += "·";
    out += name;
    if (p != 1) out += '^' + std::to_string(p);
  };
  part("kg", d.mass);
  part("m", d.length);
  part("s", d.time);
  part("rad", d.angle);
  return out;
}

std::optional<Quantity> parse_quantity(std::string_view text, std::string& error) {
  std::string s(text);
  const char* begin = s.c_str();
  char* end = nullptr;
  const double number = std::strtod(begin, &end);
  if (end == begin) {
    error = in_quotes(s) + " does not start with a number";
    return std::nullopt;
  }
  if (!std::isfinite(number)) {
    error = in_quotes(s) + " is not a finite number";
    return std::nullopt;
  }
  std::string_view rest(end);
  while (!rest.empty() && std::isspace(static_cast<unsigned char>(rest.front()))) rest.remove_prefix(1);
  while (!rest.empty() && std::isspace(static_cast<unsigned char>(rest.back()))) rest.remove_suffix(1);
  Quantity q{number, dim::none};
  if (rest.empty()) return q;
  char op = '*';
  while (true) {
    std::size_t cut = rest.find_first_of("*/·");
    std::string_view token = rest.substr(0, cut);
    // "·" is two bytes in UTF-8; find_first_of stops at its first byte.
    if (token.empty()) {
      error = "malformed unit in " + in_quotes(s);
      return std::nullopt;
    }
    double factor = 1;
    Dimension d;
    if (!parse_factor(token, factor, d, error)) return std::nullopt;
    if (op == '/') {
      q.value_si /= factor;
      q.dimension = added(q.dimension, scaled(d, -1));
    } else {
      q.value_si *= factor;
      q.dimension = added(q.dimension, d);
    }
    if (cut == std::string_view::npos) break;
    op = rest[cut] == '/' ? '/' : '*';
    std::size_t skip = (static_cast<unsigned char>(rest[cut]) == 0xC2) ? 2 : 1;
    rest.remove_prefix(cut + skip);
  }
  return q;
}

bool dimension_accepts(Dimension wanted, Dimension given) {
  if (wanted == given) return true;
  // Radians are dimensionless in SI: accept "1/s" for "rad/s" and "" for "rad".
  Dimension w = wanted, g = given;
  w.angle = 0;
  g.angle = 0;
  return w == g && given.angle == 0;
}

}  // namespace blendem

#pragma once
// Checked access to one table of a case file. Every read names its key, its
// unit and its range; `finish` rejects any key that nobody read (a typo).
// Errors are InputError with "FILE:LINE: section.key: problem".
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "blendem/core/units.hpp"
#include "blendem/core/vec3.hpp"
#include "blendem/core/input_error.hpp"

namespace blendem {

struct Range {
  double min = -1e300, max = 1e300;
  bool min_open = false, max_open = false;  // open: the bound itself is excluded
};
inline Range positive() { return {0, 1e300, true, false}; }
inline Range non_negative() { return {0, 1e300, false, false}; }

class CaseTable {
 public:
  CaseTable(const toml::table& table, std::string path, std::string file);

  // A physical quantity: a bare number (SI) or a string with a unit.
  double quantity(const std::string& key, Dimension dimension, double fallback, Range range = {});
  std::optional<double> optional_quantity(const std::string& key, Dimension dimension, Range range = {});
  double number(const std::string& key, double fallback, Range range = {});
  long long integer(const std::string& key, long long fallback, long long min, long long max);
  bool boolean(const std::string& key, bool fallback);
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  std::string text(const std::string& key, const std::string& fallback);
  // A 3-vector of quantities: [x, y, z], each a number or a string with unit.
  Vec3 vector(const std::string& key, Dimension dimension, Vec3 fallback);
  std::optional<Vec3> optional_vector(const std::string& key, Dimension dimension);
  // An array of plain numbers, each in range.
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback, Range range = {});
  // An array of quantities of one dimension (each a number in SI or a string with a unit).
  std::vector<double> quantities(const std::string& key, Dimension dimension, Range range = {});
  // An array of strings.
  std::vector<std::string> texts(const std::string& key);
  bool has(const std::string& key) const { return table_.contains(key); }
  // Whether the key holds a table ([key]) or an array of tables ([[key]]).
  bool holds_table(const std::string& key) const { return table_.get_as<toml::table>(key) != nullptr; }
  bool holds_array(const std::string& key) const { return table_.get_as<toml::array>(key) != nullptr; }
  // Whether the key holds exactly this string (a word such as "none" where a quantity may stand).
  bool holds_word(const std::string& key, const std::string& word) const {
    const auto* s = table_.get_as<std::string>(key);
    return s && s->get() == word;
  }
  // Marks a key that the caller reads from the raw table itself as known.
  void accept(const std::string& key) { read_.insert(key); }

  std::optional<CaseTable> subtable(const std::string& key);
  std::vector<CaseTable> array_of_tables(const std::string& key);

  // Throws for any key that was not read.
  void finish() const;

  // An error about `key` of this table (or the table itself when key is empty).
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  const std::string& path() const { return path_; }

 private:
  const toml::node* node(const std::string& key);
  double to_quantity(const toml::node& n, const std::string& key, Dimension dimension);
  void check_range(const std::string& key, double value, Range range, Dimension dimension) const;
  std::string where(const toml::node* n) const;
  std::string full_key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const toml::table& table_;
  std::string path_, file_;
  std::set<std::string> read_;
};

// A case file is text of at most this size; a larger one is refused before
// it is read (a folder, a device or a pipe in its place, too).
inline constexpr std::uintmax_t kMaxCaseFileBytes = 4u << 20;
// The bytes of a case (or study) file, with those checks.
std::string read_case_bytes(const std::string& file);
// Parses a case file; syntax errors become InputError with file and line.
toml::table parse_case_file(const std::string& file);
// The same for text already read; `file` names it in messages.
toml::table parse_case_text(const std::string& text, const std::string& file);

}  // namespace blendem

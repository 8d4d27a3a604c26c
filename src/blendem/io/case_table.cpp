#include "blendem/io/case_table.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "blendem/core/user_text.hpp"

namespace fs = std::filesystem;

namespace blendem {

CaseTable::CaseTable(const toml::table& table, std::string path, std::string file)
    : table_(table), path_(std::move(path)), file_(std::move(file)) {}

std::string CaseTable::where(const toml::node* n) const {
  const toml::source_region* src = n ? &n->source() : &table_.source();
  if (src->begin.line > 0) return file_ + ":" + std::to_string(src->begin.line);
  return file_;
}

void CaseTable::fail(const std::string& key, const std::string& problem) const {
  const toml::node* n = key.empty() ? nullptr : table_.get(key);
  const std::string name = key.empty() ? (path_.empty() ? std::string("(top level)") : path_) : full_key(key);
  throw InputError(where(n) + ": " + shortened(name) + ": " + problem);
}

const toml::node* CaseTable::node(const std::string& key) {
  read_.insert(key);
  return table_.get(key);
}

double CaseTable::to_quantity(const toml::node& n, const std::string& key, Dimension dimension) {
  double value = 0;
  if (auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer())) {
    value = *v;
  } else if (n.is_string()) {
    std::string error;
    auto q = parse_quantity(*n.value<std::string>(), error);
    if (!q) fail(key, error);
    if (!dimension_accepts(dimension, q->dimension))
      fail(key, "unit of the wrong dimension: " + in_quotes(*n.value<std::string>()) + " is " + to_string(q->dimension) +
                    ", expected " + to_string(dimension));
    value = q->value_si;
  } else {
    fail(key, std::string("expected a number or a quantity string, got a ") +
                  (n.is_table() ? "table" : n.is_array() ? "array" : n.is_boolean() ? "boolean" : "value"));
  }
  if (!std::isfinite(value)) fail(key, "is not a finite number");
  return value;
}

void CaseTable::check_range(const std::string& key, double value, Range r, Dimension dimension) const {
  const bool low = r.min_open ? !(value > r.min) : !(value >= r.min);
  const bool high = r.max_open ? !(value < r.max) : !(value <= r.max);
  if (!low && !high) return;
  std::ostringstream out;
  out.precision(6);
  const std::string unit = dimension == dim::none ? "" : " (SI: " + to_string(dimension) + ")";
  if (low) out << "must be " << (r.min_open ? "> " : ">= ") << r.min;
  else out << "must be " << (r.max_open ? "< " : "<= ") << r.max;
  out << unit << ", got " << value;
  fail(key, out.str());
}

double CaseTable::quantity(const std::string& key, Dimension dimension, double fallback, Range range) {
  const toml::node* n = node(key);
  if (!n) return fallback;
  const double v = to_quantity(*n, key, dimension);
  check_range(key, v, range, dimension);
  return v;
}

std::optional<double> CaseTable::optional_quantity(const std::string& key, Dimension dimension, Range range) {
  if (!table_.contains(key)) {
    read_.insert(key);
    return std::nullopt;
  }
  return quantity(key, dimension, 0, range);
}

double CaseTable::number(const std::string& key, double fallback, Range range) {
  return quantity(key, dim::none, fallback, range);
}

long long CaseTable::integer(const std::string& key, long long fallback, long long min, long long max) {
  const toml::node* n = node(key);
  if (!n) return fallback;
  long long v = 0;
  if (n->is_integer()) {
    v = *n->value<long long>();
  } else if (n->is_floating_point() && std::floor(*n->value<double>()) == *n->value<double>() &&
             std::fabs(*n->value<double>()) < 9e15) {
    v = static_cast<long long>(*n->value<double>());
  } else {
    fail(key, "expected a whole number");
  }
  if (v < min || v > max)
    fail(key, "must be between " + std::to_string(min) + " and " + std::to_string(max) + ", got " + std::to_string(v));
  return v;
}

bool CaseTable::boolean(const std::string& key, bool fallback) {
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (!n->is_boolean()) fail(key, "expected true or false");
  return *n->value<bool>();
}

std::string CaseTable::text(const std::string& key, const std::string& fallback) {
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (!n->is_string()) fail(key, "expected a string");
  return *n->value<std::string>();
}

std::string CaseTable::choice(const std::string& key, const std::string& fallback,
                              const std::vector<std::string>& allowed) {
  const std::string v = text(key, fallback);
  for (const std::string& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  fail(key, in_quotes(v) + " is not one of " + list);
}

std::optional<Vec3> CaseTable::optional_vector(const std::string& key, Dimension dimension) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(key, "expected an array of three values [x, y, z]");
  double c[3];
  for (int k = 0; k < 3; ++k) c[k] = to_quantity(*a->get(k), key, dimension);
  return Vec3{c[0], c[1], c[2]};
}

std::vector<double> CaseTable::numbers(const std::string& key, const std::vector<double>& fallback, Range range) {
  if (!has(key)) return fallback;
  return quantities(key, dim::none, range);
}

std::vector<double> CaseTable::quantities(const std::string& key, Dimension dimension, Range range) {
  const toml::node* n = node(key);
  if (!n) fail(key, "is required here");
  const toml::array* a = n->as_array();
  if (!a || a->empty()) fail(key, "expected a non-empty array of numbers");
  std::vector<double> out;
  for (std::size_t k = 0; k < a->size(); ++k) {
    out.push_back(to_quantity(*a->get(k), key, dimension));
    check_range(key, out.back(), range, dimension);
  }
  return out;
}

std::vector<std::string> CaseTable::texts(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) fail(key, "is required here");
  const toml::array* a = n->as_array();
  if (!a || a->empty()) fail(key, "expected a non-empty array of strings");
  std::vector<std::string> out;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const auto* s = a->get(k)->as_string();
    if (!s) fail(key, "expected strings, as [\"glass\", \"steel\"]");
    out.push_back(s->get());
  }
  return out;
}

Vec3 CaseTable::vector(const std::string& key, Dimension dimension, Vec3 fallback) {
  return optional_vector(key, dimension).value_or(fallback);
}

std::optional<CaseTable> CaseTable::subtable(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (!n->is_table()) fail(key, "expected a table [" + full_key(key) + "]");
  return CaseTable(*n->as_table(), full_key(key), file_);
}

std::vector<CaseTable> CaseTable::array_of_tables(const std::string& key) {
  const toml::node* n = node(key);
  std::vector<CaseTable> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables()) fail(key, "expected an array of tables [[" + full_key(key) + "]]");
  for (std::size_t i = 0; i < a->size(); ++i)
    out.emplace_back(*a->get(i)->as_table(), full_key(key) + "[" + std::to_string(i) + "]", file_);
  return out;
}

void CaseTable::finish() const {
  for (const auto& [key, value] : table_) {
    const std::string k(key.str());
    if (!read_.count(k)) {
      const std::string name = full_key(k);
      throw InputError(where(&value) + ": " + shortened(name) + ": unknown key (see cases/reference.toml for every key)");
    }
  }
}

std::string read_case_bytes(const std::string& file) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (status.type() == fs::file_type::not_found) throw InputError(file + ": no such case file");
  if (status.type() == fs::file_type::directory) throw InputError(file + ": is a folder, not a case file");
  if (!ec && status.type() != fs::file_type::regular)
    throw InputError(file + ": is not a regular file (a device, a pipe or a socket); give a case file");
  const auto size = fs::file_size(file, ec);
  if (!ec && size > kMaxCaseFileBytes)
    throw InputError(file + ": is " + std::to_string(size) + " bytes; a case file has at most " +
                     std::to_string(kMaxCaseFileBytes) + " (the meshes and beds it names are files of their own)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open the case file");
  std::string text(static_cast<std::size_t>(ec ? 0 : size), '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(text.size())) || in.peek() != EOF)
    throw InputError(file + ": cannot read the case file whole");
  return text;
}

toml::table parse_case_file(const std::string& file) { return parse_case_text(read_case_bytes(file), file); }

toml::table parse_case_text(const std::string& text, const std::string& file) {
  if (text.find('\0') != std::string::npos) throw InputError(file + ": not a text file (it holds NUL bytes)");
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    std::string desc(e.description());
    throw InputError(file + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error: " + desc);
  }
}

}  // namespace blendem

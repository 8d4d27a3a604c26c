#include "blendem/report/csv_table.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "blendem/core/input_error.hpp"

namespace blendem {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',')
      out.emplace_back();
    else if (c != '\r')
      out.back() += c;
  }
  return out;
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  CsvTable t;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ":1: empty file, no header");
  t.header = split(line);
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> cells = split(line);
    if (cells.size() != t.header.size())
      throw InputError(path + ":" + std::to_string(number) + ": " + std::to_string(cells.size()) +
                       " cells where the header has " + std::to_string(t.header.size()));
    std::vector<double> values(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      char* end = nullptr;
      const double v = std::strtod(cells[i].c_str(), &end);
      values[i] = (end != cells[i].c_str() && *end == '\0') ? v : std::nan("");
    }
    t.rows.push_back(std::move(values));
    t.text.push_back(std::move(cells));
  }
  return t;
}

}  // namespace blendem

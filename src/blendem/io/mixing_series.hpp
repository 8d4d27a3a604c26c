#pragma once
// mixing.csv: the mixing indices against time and blade rotations, one row per
// axis (x, y, z, mean) and cell ratio at every analysis interval (docs/FORMATS.md).
#include <fstream>
#include <string>
#include <vector>

#include "blendem/analysis/mixing_analysis.hpp"
#include "blendem/io/time_series.hpp"

namespace blendem {

class MixingSeriesWriter {
 public:
  // `components`: the mixture's components' names (rows of their own and two
  // more columns, fraction and segregation); empty: none.
  MixingSeriesWriter(const std::string& path, const std::vector<std::string>& components);  // new run
  MixingSeriesWriter(const std::string& path, const std::vector<std::string>& components, double resume_time,
                     double time_step);  // resumed run
  void append(double time, double rotations, const std::vector<MixingRow>& rows);
  const RowsDigest& digest() const { return csv_.digest(); }

 private:
  CsvAppender csv_;
  std::vector<std::string> components_;
};

}  // namespace blendem

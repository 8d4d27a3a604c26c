#pragma once
// The CSV time series of a run: one row per output interval.
#include <fstream>
#include <string>

#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// Keeps the header and the complete rows of a CSV whose first column is the
// time up to `resume_time` (s): what a resumed run appends after. Throws on failure.
void keep_rows_until(const std::string& path, double resume_time, double time_step);

class TimeSeriesWriter {
 public:
  // Creates (truncates) `path` and writes the header; or, to continue a
  // resumed run, keeps the rows up to `resume_time` (s) and appends after them.
  // Throws on failure.
  TimeSeriesWriter(const std::string& path, const Model& model);
  TimeSeriesWriter(const std::string& path, double resume_time, double time_step);
  void append(const Model& model, const State& state, double kinetic_energy, std::size_t leaks);

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace blendem

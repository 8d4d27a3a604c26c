#pragma once
// The CSV time series of a run: one row per output interval.
#include <fstream>
#include <sstream>
#include <string>

#include "blendem/integrate/model.hpp"
#include "blendem/io/rows_digest.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// The digest of the header and the complete rows of a CSV whose first column
// is the time, up to `resume_time` (s): what a resumed run keeps. Reads only.
// Throws on failure.
RowsDigest digest_rows_until(const std::string& path, double resume_time, double time_step);
// Keeps those rows (and no others): what a resumed run appends after.
RowsDigest keep_rows_until(const std::string& path, double resume_time, double time_step);

// A CSV that a run appends rows to, and the digest of all it holds.
class CsvAppender {
 public:
  // Creates (truncates) `path` with its header line; or keeps its rows up to
  // `resume_time` to append after them. Throws on failure; `what` names the series.
  void create(const std::string& path, const std::string& header, const std::string& what, int precision);
  void resume(const std::string& path, double resume_time, double time_step, const std::string& what, int precision);
  std::ostringstream& rows() { return rows_; }  // the text of the rows being added
  void commit();                                 // writes and flushes them; throws on failure
  const RowsDigest& digest() const { return digest_; }

 private:
  std::string path_;
  std::ofstream out_;
  std::ostringstream rows_;
  RowsDigest digest_;
};

class TimeSeriesWriter {
 public:
  // Creates (truncates) `path` and writes the header; or, to continue a
  // resumed run, keeps the rows up to `resume_time` (s) and appends after them.
  // Throws on failure.
  TimeSeriesWriter(const std::string& path, const Model& model);
  TimeSeriesWriter(const std::string& path, double resume_time, double time_step);
  void append(const Model& model, const State& state, double kinetic_energy, std::size_t leaks);
  const RowsDigest& digest() const { return csv_.digest(); }

 private:
  CsvAppender csv_;
};

}  // namespace blendem

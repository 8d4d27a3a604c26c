#include "blendem/io/time_series.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "blendem/core/atomic_file.hpp"
#include "blendem/io/checkpoint.hpp"

namespace blendem {

void RowsDigest::add(std::string_view text) {
  hash = content_hash(text.data(), text.size(), hash);
  for (char c : text) lines += c == '\n';
}

namespace {

// The header and the complete rows up to the resume time, each with its '\n'.
std::vector<std::string> rows_until(const std::string& path, double resume_time, double time_step) {
  std::vector<std::string> kept;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the CSV to continue it");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  // Complete lines only: a run killed mid-write leaves a torn last line.
  std::size_t start = 0;
  for (std::size_t end = text.find('\n'); end != std::string::npos; end = text.find('\n', start)) {
    const std::string line = text.substr(start, end - start + 1);
    start = end + 1;
    if (kept.empty()) {
      kept.push_back(line);  // the header
      continue;
    }
    // The rows up to the checkpoint; later rows are written again.
    char* parsed = nullptr;
    const double t = std::strtod(line.c_str(), &parsed);
    if (parsed != line.c_str() && *parsed == ',' && t <= resume_time + 0.5 * time_step) kept.push_back(line);
  }
  if (kept.empty()) throw std::runtime_error(path + ": the CSV has no header; cannot continue it");
  return kept;
}

}  // namespace

RowsDigest digest_rows_until(const std::string& path, double resume_time, double time_step) {
  RowsDigest d;
  for (const std::string& l : rows_until(path, resume_time, time_step)) d.add(l);
  return d;
}

RowsDigest keep_rows_until(const std::string& path, double resume_time, double time_step) {
  const std::vector<std::string> kept = rows_until(path, resume_time, time_step);
  RowsDigest d;
  for (const std::string& l : kept) d.add(l);
  write_file_atomically(path, [&](std::ostream& out) {
    for (const std::string& l : kept) out << l;
  });
  return d;
}

void CsvAppender::create(const std::string& path, const std::string& header, const std::string& what,
                         int precision) {
  path_ = path;
  out_.open(path, std::ios::trunc);
  if (!out_) throw std::runtime_error(path + ": cannot write the " + what);
  rows_.precision(precision);
  rows_ << header << "\n";
  commit();
}

void CsvAppender::resume(const std::string& path, double resume_time, double time_step, const std::string& what,
                         int precision) {
  path_ = path;
  digest_ = keep_rows_until(path, resume_time, time_step);
  out_.open(path, std::ios::app);
  if (!out_) throw std::runtime_error(path + ": cannot append to the " + what);
  rows_.precision(precision);
}

void CsvAppender::commit() {
  const std::string text = rows_.str();
  rows_.str("");
  out_ << text;
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed (disk full?)");
  digest_.add(text);
}

TimeSeriesWriter::TimeSeriesWriter(const std::string& path, const Model& model) {
  std::string header = "time_s,kinetic_energy_J,max_overlap_fraction,contacts,wall_contacts,leaks";
  for (const Body& b : model.bodies)
    header += "," + b.name + "_torque_Nm," + b.name + "_power_W," + b.name + "_force_x_N," + b.name +
              "_force_y_N," + b.name + "_force_z_N";
  csv_.create(path, header, "time series", 10);
}

TimeSeriesWriter::TimeSeriesWriter(const std::string& path, double resume_time, double time_step) {
  csv_.resume(path, resume_time, time_step, "time series", 10);
}

void TimeSeriesWriter::append(const Model& model, const State& state, double kinetic_energy, std::size_t leaks) {
  const StepDiagnostics& d = state.diagnostics;
  std::ostringstream& out = csv_.rows();
  out << state.time << "," << kinetic_energy << "," << d.max_overlap_fraction << "," << d.contacts << ","
      << d.wall_contacts << "," << leaks;
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const BodyLoad& l = state.loads[b];
    out << "," << l.torque << "," << l.power << "," << l.force.x << "," << l.force.y << "," << l.force.z;
  }
  out << "\n";
  csv_.commit();
}

}  // namespace blendem

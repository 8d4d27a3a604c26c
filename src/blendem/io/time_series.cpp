#include "blendem/io/time_series.hpp"

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "blendem/core/atomic_file.hpp"

namespace blendem {

TimeSeriesWriter::TimeSeriesWriter(const std::string& path, const Model& model) : path_(path), out_(path) {
  if (!out_) throw std::runtime_error(path + ": cannot write the time series");
  out_ << "time_s,kinetic_energy_J,max_overlap_fraction,contacts,wall_contacts,leaks";
  for (const Body& b : model.bodies)
    out_ << "," << b.name << "_torque_Nm," << b.name << "_power_W," << b.name << "_force_x_N," << b.name
         << "_force_y_N," << b.name << "_force_z_N";
  out_ << "\n";
  out_.precision(10);
}

void keep_rows_until(const std::string& path, double resume_time, double time_step) {
  std::vector<std::string> kept;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot read the CSV to continue it");
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();
    // Complete lines only: a run killed mid-write leaves a torn last line.
    std::size_t start = 0;
    for (std::size_t end = text.find('\n'); end != std::string::npos; end = text.find('\n', start)) {
      const std::string line = text.substr(start, end - start);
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
    if (kept.empty()) throw std::runtime_error(path + ": the time series has no header; cannot continue it");
  }
  write_file_atomically(path, [&](std::ostream& out) {
    for (const std::string& l : kept) out << l << "\n";
  });
}

TimeSeriesWriter::TimeSeriesWriter(const std::string& path, double resume_time, double time_step) : path_(path) {
  keep_rows_until(path, resume_time, time_step);
  out_.open(path, std::ios::app);
  if (!out_) throw std::runtime_error(path + ": cannot append to the time series");
  out_.precision(10);
}

void TimeSeriesWriter::append(const Model& model, const State& state, double kinetic_energy, std::size_t leaks) {
  const StepDiagnostics& d = state.diagnostics;
  out_ << state.time << "," << kinetic_energy << "," << d.max_overlap_fraction << "," << d.contacts << ","
       << d.wall_contacts << "," << leaks;
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const BodyLoad& l = state.loads[b];
    out_ << "," << l.torque << "," << l.power << "," << l.force.x << "," << l.force.y << "," << l.force.z;
  }
  out_ << "\n";
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed (disk full?)");
}

}  // namespace blendem

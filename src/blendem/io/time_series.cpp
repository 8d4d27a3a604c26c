#include "blendem/io/time_series.hpp"

#include <stdexcept>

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

#include "blendem/io/mixing_series.hpp"

#include <stdexcept>

#include "blendem/io/time_series.hpp"

namespace blendem {

MixingSeriesWriter::MixingSeriesWriter(const std::string& path) : path_(path), out_(path) {
  if (!out_) throw std::runtime_error(path + ": cannot write the mixing series");
  out_ << "time_s,rotations,axis,ratio,cell_side_m,cells_kept,n_rand,lacey,lacey_std_error,kramer,ashton_valentin,"
          "rsd,unlike_contacts\n";
  out_.precision(8);
}

MixingSeriesWriter::MixingSeriesWriter(const std::string& path, double resume_time, double time_step) : path_(path) {
  keep_rows_until(path, resume_time, time_step);
  out_.open(path, std::ios::app);
  if (!out_) throw std::runtime_error(path + ": cannot append to the mixing series");
  out_.precision(8);
}

void MixingSeriesWriter::append(double time, double rotations, const std::vector<MixingRow>& rows) {
  static const char* kAxis[] = {"x", "y", "z", "mean"};
  for (const MixingRow& r : rows) {
    out_ << time << "," << rotations << "," << kAxis[r.axis] << "," << r.ratio << "," << r.side << ",";
    if (r.axis == 3) {
      out_ << ",," << r.cells.lacey << "," << r.cells.lacey_std_error << ",,,," << r.unlike_contacts << "\n";
      continue;
    }
    const CellIndices& c = r.cells;
    out_ << c.cells_kept << "," << c.n_rand << "," << c.lacey << "," << c.lacey_std_error << "," << c.kramer << ","
         << c.ashton_valentin << "," << c.rsd << "," << r.unlike_contacts << "\n";
  }
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed (disk full?)");
}

}  // namespace blendem

#include "blendem/io/mixing_series.hpp"

#include <sstream>
#include <stdexcept>

#include "blendem/io/time_series.hpp"

namespace blendem {

MixingSeriesWriter::MixingSeriesWriter(const std::string& path) {
  csv_.create(path,
              "time_s,rotations,axis,ratio,cell_side_m,cells_kept,n_rand,lacey,lacey_std_error,kramer,ashton_valentin,"
              "rsd,unlike_contacts",
              "mixing series", 8);
}

MixingSeriesWriter::MixingSeriesWriter(const std::string& path, double resume_time, double time_step) {
  csv_.resume(path, resume_time, time_step, "mixing series", 8);
}

void MixingSeriesWriter::append(double time, double rotations, const std::vector<MixingRow>& rows) {
  static const char* kAxis[] = {"x", "y", "z", "mean"};
  std::ostringstream& out = csv_.rows();
  for (const MixingRow& r : rows) {
    out << time << "," << rotations << "," << kAxis[r.axis] << "," << r.ratio << "," << r.side << ",";
    if (r.axis == 3) {
      out << ",," << r.cells.lacey << "," << r.cells.lacey_std_error << ",,,," << r.unlike_contacts << "\n";
      continue;
    }
    const CellIndices& c = r.cells;
    out << c.cells_kept << "," << c.n_rand << "," << c.lacey << "," << c.lacey_std_error << "," << c.kramer << ","
        << c.ashton_valentin << "," << c.rsd << "," << r.unlike_contacts << "\n";
  }
  csv_.commit();
}

}  // namespace blendem

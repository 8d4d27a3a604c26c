#include "blendem/io/mixing_series.hpp"

#include <sstream>
#include <stdexcept>

#include "blendem/io/time_series.hpp"

namespace blendem {

MixingSeriesWriter::MixingSeriesWriter(const std::string& path, const std::vector<std::string>& components)
    : components_(components) {
  csv_.create(path,
              std::string("time_s,rotations,axis,ratio,cell_side_m,cells_kept,n_rand,lacey,lacey_std_error,kramer,"
                          "ashton_valentin,rsd,unlike_contacts") +
                  (components.empty() ? "" : ",fraction,segregation"),
              "mixing series", 8);
}

MixingSeriesWriter::MixingSeriesWriter(const std::string& path, const std::vector<std::string>& components,
                                       double resume_time, double time_step)
    : components_(components) {
  csv_.resume(path, resume_time, time_step, "mixing series", 8);
}

void MixingSeriesWriter::append(double time, double rotations, const std::vector<MixingRow>& rows) {
  static const char* kAxis[] = {"x", "y", "z", "mean"};
  std::ostringstream& out = csv_.rows();
  const char* tail = components_.empty() ? "\n" : ",,\n";  // a median row has no fraction nor segregation
  for (const MixingRow& r : rows) {
    const bool component = r.component >= 0;
    out << time << "," << rotations << ","
        << (component ? components_.at(static_cast<std::size_t>(r.component)) : kAxis[r.axis]) << "," << r.ratio
        << "," << r.side << ",";
    if (r.axis == 3) {
      out << ",," << r.cells.lacey << "," << r.cells.lacey_std_error << ",,,," << r.unlike_contacts << tail;
      continue;
    }
    const CellIndices& c = r.cells;
    out << c.cells_kept << "," << c.n_rand << "," << c.lacey << "," << c.lacey_std_error << "," << c.kramer << ","
        << c.ashton_valentin << "," << c.rsd << ",";
    if (component)
      out << "," << c.y << "," << r.segregation << "\n";
    else
      out << r.unlike_contacts << tail;
  }
  csv_.commit();
}

}  // namespace blendem

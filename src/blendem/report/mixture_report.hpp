#pragma once
// The report's section on a mixture of bead groups ([[particles]]): each
// component's Lacey index (p its volume share) and vertical segregation
// index against blade rotations, from mixing.csv.
#include <filesystem>

#include "blendem/report/html_page.hpp"
#include "blendem/report/run_data.hpp"

namespace blendem {

// Nothing when the run has no groups; `ratio` is the cell ratio drawn.
void mixture_section(HtmlPage& page, const std::filesystem::path& fig, const RunData& run, double ratio);

// One component's curves from mixing.csv at one cell ratio.
struct ComponentCurve {
  std::string name;
  std::vector<double> time, rotations, lacey, std_error, fraction, segregation;
};
std::vector<ComponentCurve> component_curves(const CsvTable& mixing, const std::vector<std::string>& names,
                                             double ratio);

}  // namespace blendem

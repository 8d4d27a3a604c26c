#include "blendem/report/mixture_report.hpp"

#include <cmath>

#include "blendem/render/bed_pictures.hpp"
#include "blendem/report/gnuplot.hpp"
#include "blendem/report/run_report.hpp"

namespace blendem {

std::vector<ComponentCurve> component_curves(const CsvTable& mixing, const std::vector<std::string>& names,
                                             double ratio) {
  std::vector<ComponentCurve> out(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) out[k].name = names[k];
  const int t = mixing.column("time_s"), rot = mixing.column("rotations"), axis = mixing.column("axis"),
            rat = mixing.column("ratio"), m = mixing.column("lacey"), se = mixing.column("lacey_std_error"),
            p = mixing.column("fraction"), s = mixing.column("segregation");
  if (t < 0 || axis < 0 || rat < 0 || m < 0 || p < 0 || s < 0) return out;
  for (std::size_t i = 0; i < mixing.rows.size(); ++i) {
    const std::vector<double>& row = mixing.rows[i];
    if (row[rat] != ratio) continue;
    for (ComponentCurve& c : out)
      if (mixing.text[i][axis] == c.name) {
        c.time.push_back(row[t]);
        c.rotations.push_back(rot >= 0 ? row[rot] : 0);
        c.lacey.push_back(row[m]);
        c.std_error.push_back(se >= 0 ? row[se] : NAN);
        c.fraction.push_back(row[p]);
        c.segregation.push_back(row[s]);
      }
  }
  return out;
}

void mixture_section(HtmlPage& page, const std::filesystem::path& fig, const RunData& run, double ratio) {
  const Case& c = run.run_case;
  const std::vector<ParticleGroup>& groups = c.particles.groups;
  if (groups.empty()) return;
  page.heading("The mixture's components");
  std::vector<std::string> names;
  for (const ParticleGroup& g : groups) names.push_back(g.name);
  const std::vector<ComponentCurve> curves = component_curves(run.mixing, names, ratio);
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const ParticleGroup& g = groups[k];
    const Material& m = c.model.materials.materials[g.type];
    const ComponentCurve& cv = curves[k];
    const bool any = !cv.time.empty();
    rows.push_back({g.name, group_colour_name(k), m.name, std::to_string(g.count), format_number(m.diameter * 1e3, 4),
                    format_number(m.density, 4), any ? format_number(cv.fraction.back(), 4) : "–",
                    any ? format_number(cv.lacey.back(), 3) : "–", any ? format_number(cv.std_error.back(), 2) : "–",
                    any ? format_number(cv.segregation.back(), 3) : "–"});
  }
  page.table({"group", "colour", "material", "beads", "d (mm, volume-mean)", "ρ (kg/m³)", "volume share p",
              "Lacey M at the end", "std. error", "segregation at the end"},
             rows);
  if (curves.empty() || curves[0].time.empty()) {
    page.paragraph("This run wrote no component rows in mixing.csv.");
    return;
  }
  std::vector<PlotLine> lacey, segregation;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const std::string file = "component_" + std::to_string(k) + ".dat";
    const ComponentCurve& cv = curves[k];
    write_plot_data((fig / file).string(), {cv.time, cv.rotations, cv.lacey, cv.segregation},
                    "time_s rotations lacey segregation");
    lacey.push_back({file, "2:3", cv.name, "linespoints"});
    segregation.push_back({file, "2:4", cv.name, "linespoints"});
  }
  const bool turning = curves[0].rotations.back() > 0;
  if (!turning)
    for (std::vector<PlotLine>* lines : {&lacey, &segregation})
      for (PlotLine& l : *lines) l.using_ = "1:" + l.using_.substr(2);
  const std::string x = turning ? "blade rotations" : "time (s)";
  // gnuplot refuses a panel without a single point.
  bool finite_m = false, finite_s = false;
  for (const ComponentCurve& cv : curves) {
    for (double v : cv.lacey) finite_m |= std::isfinite(v);
    for (double v : cv.segregation) finite_s |= std::isfinite(v);
  }
  Figure f{"components", {}, 1300, 460};
  if (finite_m)
    f.panels.push_back({"Lacey index of each component (p its volume share)", x, "M", lacey, false,
                        "set yrange [-0.05:1.1]"});
  if (finite_s)
    f.panels.push_back({"vertical segregation index", x, "S", segregation, false, "set yrange [-1.05:1.05]"});
  if (f.panels.empty()) {
    page.paragraph("No component index was defined at any time (every sampling cell discarded, or one component).");
    return;
  }
  if (!finite_m)
    page.paragraph("Every sampling cell was discarded at every time: no component's Lacey index is drawn.");
  if (f.panels.size() == 1) f.width = 800;
  render_figure(fig.string(), f);
  page.figure((fig / "components.png").string(),
              "Each component against the rest: the Lacey index with p the component's volume share and each "
              "cell's volume share of it, and the segregation index S (+1: all of it on top, −1: all at the "
              "bottom, 0: its mean height the bed's; docs/ANALYSIS.md).",
              "components.svg");
}

}  // namespace blendem

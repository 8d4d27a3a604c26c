#include "blendem/report/study_report.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "blendem/core/constants.hpp"
#include "blendem/core/atomic_file.hpp"
#include "blendem/report/gnuplot.hpp"
#include "blendem/report/html_page.hpp"
#include "blendem/report/mixture_report.hpp"
#include "blendem/report/run_report.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

const char* kAxisTitle[] = {"x (across the shaft)", "y (vertical)", "z (along the shaft)", "mean of x, y, z"};

struct CaseFigures {
  std::string name;
  LaceyCurve lacey;
  SurfaceSummary surface;
  double speed_rpm = 0, torque = NAN, power = NAN;
  std::size_t particles = 0;
  double wall = NAN, rate = NAN;
  std::vector<ComponentCurve> components;  // a mixture's ([[particles]] groups)
};

// M and S of every case's components against rotations, side by side.
void component_figure(HtmlPage& page, const fs::path& fig, const std::vector<CaseFigures>& cases) {
  PlotPanel m{"Lacey index of each component (p its volume share)", "blade rotations", "M", {}, false,
              "set yrange [-0.05:1.1]"};
  PlotPanel seg{"vertical segregation index", "blade rotations", "S", {}, false, "set yrange [-1.05:1.05]"};
  for (const CaseFigures& c : cases)
    for (std::size_t k = 0; k < c.components.size(); ++k) {
      const ComponentCurve& cv = c.components[k];
      const std::string file = c.name + "_component_" + std::to_string(k) + ".dat";
      write_plot_data((fig / file).string(), {cv.time, cv.rotations, cv.lacey, cv.segregation});
      m.lines.push_back({file, "2:3", c.name + ": " + cv.name, "linespoints"});
      seg.lines.push_back({file, "2:4", c.name + ": " + cv.name, "linespoints"});
    }
  if (m.lines.empty()) return;
  const Figure f{"study_components", {m, seg}, 1500, 520};
  render_figure(fig.string(), f);
  page.figure((fig / "study_components.png").string(),
              "Each case's components against blade rotations: the Lacey index of each against the rest (p its "
              "volume share) and its vertical segregation index (+1 all on top, −1 all at the bottom; "
              "docs/ANALYSIS.md).",
              "study_components.svg");
}

}  // namespace

std::string write_study_report(const std::string& study_name, const std::string& dir,
                               const std::vector<StudyRun>& runs) {
  const fs::path fig = fs::path(dir) / "report";
  fs::create_directories(fig);
  std::vector<CaseFigures> cases;
  std::vector<std::vector<std::string>> rows;
  std::ofstream csv(fs::path(dir) / "summary.csv");
  csv << "case,status,particles,speed_rpm,simulated_s,rotations,M_x,M_y,M_z,M_mean,M_mean_at_5_rotations,"
         "surface_highest_m_s,surface_central_m_s,torque_Nm,power_W,wall_s,particle_steps_per_s\n";
  csv.precision(6);
  for (const StudyRun& r : runs) {
    CaseFigures c;
    c.name = r.name;
    if (r.status != "finished") {
      rows.push_back({r.name, r.status});
      csv << r.name << "," << r.status << "\n";
      continue;
    }
    const RunData run = read_run(r.dir);
    const std::vector<double> ratios = mixing_ratios(run.mixing);
    if (!ratios.empty()) c.lacey = lacey_curve(run.mixing, ratios.front());
    std::vector<std::string> names;
    for (const ParticleGroup& g : run.run_case.particles.groups) names.push_back(g.name);
    if (!ratios.empty() && !names.empty()) c.components = component_curves(run.mixing, names, ratios.front());
    c.surface = surface_summary(run.surface);
    const Model& model = run.run_case.model;
    const int b = blade_body(model);
    double from = 0;
    if (b >= 0) {
      const RotationMotion& m = model.bodies[b].motion;
      c.speed_rpm = m.speed * 60 / (2 * kPi);
      from = last_rotation_start(m, run.run_case.duration);
      c.torque = mean_after(run.series, model.bodies[b].name + "_torque_Nm", from);
      c.power = mean_after(run.series, model.bodies[b].name + "_power_W", from);
    }
    c.particles = run.summary.value("particles", std::size_t{0});
    c.wall = run.summary.value("wall_time_s", NAN);
    c.rate = run.summary.value("particle_steps_per_second", NAN);
    auto last = [&](int a) { return c.lacey.m[a].empty() ? NAN : c.lacey.m[a].back(); };
    const double rotations = c.lacey.rotations.empty() ? NAN : c.lacey.rotations.back();
    const double at5 = interpolate(c.lacey.rotations, c.lacey.m[3], 5.0);
    const SurfaceProfiles& p = c.surface.profiles;
    csv << r.name << ",finished," << c.particles << "," << c.speed_rpm << "," << run.run_case.duration << ","
        << rotations << "," << last(0) << "," << last(1) << "," << last(2) << "," << last(3) << "," << at5 << ","
        << p.highest << "," << p.central << "," << c.torque << "," << c.power << "," << c.wall << "," << c.rate << "\n";
    rows.push_back({r.name, "finished", std::to_string(c.particles), format_number(c.speed_rpm, 3),
                    format_number(rotations, 3), format_number(last(0), 3), format_number(last(1), 3),
                    format_number(last(2), 3), format_number(last(3), 3), format_number(at5, 3),
                    format_number(p.highest, 3), format_number(p.central, 3), format_number(c.torque, 3),
                    format_number(c.power, 3), format_number(c.wall, 4), format_number(c.rate, 3)});
    cases.push_back(std::move(c));
  }
  csv.close();

  HtmlPage page("blendem study: " + study_name);
  page.paragraph("Study folder <code>" + html_escape(fs::absolute(dir).string()) +
                 "</code>. Each case has its own report (links in the table); the figures below set the cases "
                 "side by side, as the paper's Figs 11–18. Data: <code>summary.csv</code>.");
  page.heading("Summary");
  std::vector<std::vector<std::string>> linked = rows;
  page.table({"case", "status", "particles", "rpm", "rotations", "M_x", "M_y", "M_z", "M mean", "M mean at 5 rot.",
              "highest surface speed (m/s)", "central surface speed (m/s)", "torque (N·m)", "power (W)",
              "wall time (s)", "particle-steps/s"},
             linked);
  std::string links;
  for (const StudyRun& r : runs)
    if (r.status == "finished")
      links += "<a href=\"" + html_escape(r.name) + "/report.html\">" + html_escape(r.name) + "</a> ";
  page.paragraph("Case reports: " + links);

  if (!cases.empty()) {
    for (const CaseFigures& c : cases) {
      write_plot_data((fig / (c.name + "_lacey.dat")).string(),
                      {c.lacey.time, c.lacey.rotations, c.lacey.m[0], c.lacey.m[1], c.lacey.m[2], c.lacey.m[3]});
      std::vector<double> x_mm, z_mm;
      for (double v : c.surface.profiles.x) x_mm.push_back(1e3 * v);
      for (double v : c.surface.profiles.z) z_mm.push_back(1e3 * v);
      write_plot_data((fig / (c.name + "_profile_x.dat")).string(), {x_mm, c.surface.profiles.along_x});
      write_plot_data((fig / (c.name + "_profile_z.dat")).string(), {z_mm, c.surface.profiles.along_z});
    }
    for (int by_rotations = 0; by_rotations < 2; ++by_rotations) {
      Figure f{by_rotations ? "study_lacey_rotations" : "study_lacey_time", {}, 1600, 900};
      for (int a = 0; a < 4; ++a) {
        PlotPanel p{a < 3 ? std::string("M along ") + kAxisTitle[a] : std::string("M, ") + kAxisTitle[a],
                    by_rotations ? "blade rotations" : "time (s)",
                    "M",
                    {},
                    false,
                    "set yrange [-0.05:1.1]"};
        for (const CaseFigures& c : cases)
          p.lines.push_back(
              {c.name + "_lacey.dat", std::string(by_rotations ? "2" : "1") + ":" + std::to_string(3 + a), c.name});
        f.panels.push_back(p);
      }
      f.columns = 2;
      render_figure(fig.string(), f);
      page.figure((fig / (f.name + ".png")).string(),
                  by_rotations ? "The Lacey index of every case against blade rotations, per axis."
                               : "The Lacey index of every case against time, per axis.",
                  f.name + ".svg");
    }
    component_figure(page, fig, cases);
    Figure prof{"study_surface_profiles", {}, 1500, 480};
    PlotPanel px{"surface speed along x (middle of z)", "x (mm)", "speed (m/s)", {}, false, "set yrange [0:*]"};
    PlotPanel pz{"surface speed along z (middle of x)", "z (mm)", "speed (m/s)", {}, false, "set yrange [0:*]"};
    for (const CaseFigures& c : cases) {
      px.lines.push_back({c.name + "_profile_x.dat", "1:2", c.name, "linespoints"});
      pz.lines.push_back({c.name + "_profile_z.dat", "1:2", c.name, "linespoints"});
    }
    prof.panels = {px, pz};
    render_figure(fig.string(), prof);
    page.figure((fig / "study_surface_profiles.png").string(),
                "Rotation-averaged surface speed profiles of every case (the paper's Fig. 4).",
                "study_surface_profiles.svg");
  }
  // The last mixing state of each case, from its own report.
  bool heading = false;
  for (const StudyRun& r : runs) {
    if (r.status != "finished" || !fs::is_directory(fs::path(r.dir) / "report")) continue;
    fs::path last;
    for (const auto& e : fs::directory_iterator(fs::path(r.dir) / "report")) {
      const std::string n = e.path().filename().string();
      if (n.rfind("state_", 0) == 0 && e.path().extension() == ".png" && (last.empty() || e.path() > last))
        last = e.path();
    }
    if (last.empty()) continue;
    if (!heading) page.heading("Mixing states at the end");
    heading = true;
    const bool mixture = fs::exists(fs::path(r.dir) / "report" / "components.png");
    page.figure(last.string(), r.name + (mixture ? ": the last snapshot (each bead in its group's colour)"
                                                  : ": the last snapshot (black below, white above each median plane)"));
  }
  const std::string html = (fs::path(dir) / "report.html").string();
  write_file_atomically(html, [&](std::ostream& out) { out << page.finish(); });
  return html;
}

}  // namespace blendem

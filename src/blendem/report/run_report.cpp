#include "blendem/report/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "blendem/core/constants.hpp"
#include "blendem/core/atomic_file.hpp"
#include "blendem/io/labels_file.hpp"
#include "blendem/io/snapshot.hpp"
#include "blendem/render/bed_pictures.hpp"
#include "blendem/report/gnuplot.hpp"
#include "blendem/report/html_page.hpp"
#include "blendem/report/mixture_report.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

const char* kAxisName[] = {"x", "y", "z", "mean"};
const char* kAxisLegend[] = {"M along x", "M along y", "M along z", "M, mean of x, y, z"};

std::string text_of(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) return "–";
  const nlohmann::json& v = j[key];
  if (v.is_number()) return format_number(v.get<double>(), 5);
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::vector<std::filesystem::path> snapshots_of(const std::string& dir) {
  std::vector<fs::path> out;
  const fs::path d = fs::path(dir) / "snapshots";
  if (!fs::is_directory(d)) return out;
  for (const auto& e : fs::directory_iterator(d))
    if (e.path().extension() == ".bin" && e.path().filename().string().rfind("snapshot_", 0) == 0)
      out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

struct Report {
  const RunData& run;
  fs::path fig;
  HtmlPage page;
  const Model& model;
  LaceyCurve main;  // the first ratio

  void figure(const Figure& f, const std::string& caption) {
    render_figure(fig.string(), f);
    page.figure((fig / (f.name + ".png")).string(), caption, f.name + ".svg");
  }

  void case_section() {
    const Case& c = run.run_case;
    page.heading("The case");
    const Material& m = model.materials.materials.at(0);
    std::vector<std::vector<std::string>> rows = {
        {"case", c.name},
        {"particles", format_number(static_cast<double>(run.summary.value("particles", 0)), 7)},
        {"diameter (mm)", format_number(m.diameter * 1e3)},
        {"density (kg/m³)", format_number(m.density)},
        model.materials.contact_model == ContactModel::hertz_mindlin
            ? std::vector<std::string>{"Hertz–Mindlin: E (MPa), ν",
                                       format_number(m.youngs_modulus * 1e-6) + ", " + format_number(m.poisson_ratio)}
            : std::vector<std::string>{"stiffness (N/m)", format_number(m.stiffness)},
        {"restitution, friction", format_number(m.restitution) + ", " + format_number(m.friction)},
        {"time step (s)", format_number(model.time_step)},
        {"duration (s)", format_number(c.duration)},
        {"status", text_of(run.summary, "status")},
    };
    if (!c.particles.groups.empty()) {  // a mixture: its groups, each in "The mixture's components"
      std::string groups;
      for (const ParticleGroup& g : c.particles.groups) {
        const Material& gm = model.materials.materials[g.type];
        groups += (groups.empty() ? "" : "; ") + g.name + " (" + gm.name + ", " + format_number(gm.diameter * 1e3) +
                  " mm)";
      }
      rows.erase(rows.begin() + 2, rows.begin() + 6);
      rows.insert(rows.begin() + 2, {"groups", groups});
      rows.insert(rows.begin() + 3,
                  {"contact law", model.materials.contact_model == ContactModel::hertz_mindlin ? "Hertz–Mindlin"
                                                                                              : "linear"});
    }
    if (c.coarse_grain != 1)
      rows.insert(rows.begin() + 1,
                  {"coarse grain", "l = " + format_number(c.coarse_grain) + ": each bead stands for " +
                                       format_number(c.coarse_grain * c.coarse_grain * c.coarse_grain) + " of the case's " +
                                       format_number(static_cast<double>(c.original_count), 7) + " beads of " +
                                       format_number(c.original_material.diameter * 1e3) + " mm (docs/COARSE_GRAIN.md)"});
    for (const Body& b : model.bodies)
      rows.push_back({"body " + b.name, b.motion.enabled ? format_number(b.motion.speed * 60 / (2 * kPi)) + " rpm"
                                                         : std::string(b.is_container ? "container" : "at rest")});
    page.table({"", "value"}, rows);
    if (run.fill.is_object()) {
      page.heading("The filled bed (t = 0)", 3);
      page.table(
          {"bed height (mm)", "fill fraction", "solids fraction", "settle time (s)"},
          {{run.fill.contains("bed_height_m") ? format_number(run.fill["bed_height_m"].get<double>() * 1e3) : "–",
            text_of(run.fill, "fill_fraction"), text_of(run.fill, "solids_fraction"),
            run.fill.contains("settle") ? text_of(run.fill["settle"], "time_s") : "not settled"}});
    }
  }

  void mixing_section() {
    page.heading("Mixing");
    if (main.time.empty()) {
      page.paragraph("This run wrote no mixing indices (analysis.interval = 0).");
      return;
    }
    bool any = false;
    for (int a = 0; a < 4; ++a)
      for (double v : main.m[a]) any = any || std::isfinite(v);
    if (!any) {
      page.paragraph("Every sampling cell was discarded at every time (fewer beads than " +
                     format_number(100 * run.run_case.analysis.keep_fraction, 3) +
                     "% of the close-packed count): the bed is too shallow for cells of " +
                     format_number(main.side * 1e3) + " mm; give smaller analysis.ratios.");
      return;
    }
    write_plot_data((fig / "lacey.dat").string(),
                    {main.time, main.rotations, main.m[0], main.m[1], main.m[2], main.m[3], main.std_error[0],
                     main.std_error[1], main.std_error[2]},
                    "time_s rotations M_x M_y M_z M_mean SE_x SE_y SE_z");
    auto lacey_lines = [](const std::string& x) {
      std::vector<PlotLine> lines;
      for (int a = 0; a < 4; ++a) lines.push_back({"lacey.dat", x + ":" + std::to_string(3 + a), kAxisLegend[a]});
      return lines;
    };
    const std::string range = "set yrange [-0.05:1.1]";
    char ratio_text[96];
    std::snprintf(ratio_text, sizeof ratio_text, "cell ratio %g (side %.2f mm)", main.ratio, main.side * 1e3);
    figure(
        {"lacey_time",
         {{std::string("Lacey index against time, ") + ratio_text, "time (s)", "M", lacey_lines("1"), false, range}}},
        "Lacey mixing index M of the three median-plane classifications and their mean against time (SPEC §6; "
        "paper Figs 11–18).");
    figure({"lacey_rotations",
            {{std::string("Lacey index against blade rotations, ") + ratio_text, "blade rotations", "M",
              lacey_lines("2"), false, range}}},
           "The same against the number of blade rotations.");

    // Final values per ratio and axis.
    const std::vector<double> ratios = mixing_ratios(run.mixing);
    std::vector<std::vector<std::string>> rows;
    const CsvTable& t = run.mixing;
    const double last_time = main.time.back();
    const int c_time = t.column("time_s"), c_axis = t.column("axis"), c_ratio = t.column("ratio");
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      if (t.rows[i][c_time] != last_time) continue;
      std::vector<std::string> row = {format_number(t.rows[i][c_ratio]), t.text[i][c_axis]};
      for (const char* col : {"cell_side_m", "cells_kept", "n_rand", "lacey", "lacey_std_error", "kramer",
                              "ashton_valentin", "rsd", "unlike_contacts"}) {
        const int c = t.column(col);
        const double v = c >= 0 ? t.rows[i][c] : std::nan("");
        row.push_back(std::string(col) == "cell_side_m" ? format_number(v * 1e3) : format_number(v));
      }
      rows.push_back(row);
    }
    page.heading("Indices at the end (t = " + format_number(last_time) + " s, " + format_number(main.rotations.back()) +
                     " rotations)",
                 3);
    page.table({"ratio", "axis", "cell (mm)", "cells kept", "N_rand", "Lacey M", "std. error", "Kramer",
                "Ashton–Valentin", "RSD", "unlike contacts"},
               rows);
    // M at whole rotations.
    std::vector<std::vector<std::string>> at_rotations;
    for (double r : {0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 15.0, 20.0, 40.0}) {
      if (r > main.rotations.back() + 1e-9) break;
      std::vector<std::string> row = {format_number(r), format_number(interpolate(main.rotations, main.time, r))};
      for (int a = 0; a < 4; ++a) row.push_back(format_number(interpolate(main.rotations, main.m[a], r), 3));
      at_rotations.push_back(row);
    }
    if (!at_rotations.empty()) {
      page.heading("Lacey index after whole rotations", 3);
      page.table({"rotations", "time (s)", "M_x", "M_y", "M_z", "M mean"}, at_rotations);
    }
    if (ratios.size() > 1) {
      std::vector<double> r_col, m_col[4];
      for (double ratio : ratios) {
        const LaceyCurve c = lacey_curve(run.mixing, ratio);
        r_col.push_back(ratio);
        for (int a = 0; a < 4; ++a) m_col[a].push_back(c.m[a].empty() ? std::nan("") : c.m[a].back());
      }
      write_plot_data((fig / "ratios.dat").string(), {r_col, m_col[0], m_col[1], m_col[2], m_col[3]},
                      "ratio M_x M_y M_z M_mean");
      std::vector<PlotLine> lines;
      for (int a = 0; a < 4; ++a)
        lines.push_back({"ratios.dat", "1:" + std::to_string(2 + a), kAxisLegend[a], "linespoints"});
      figure({"lacey_ratios",
              {{"Lacey index at the end against the cell ratio", "sample-cell / particle volume", "M", lines, true,
                range}}},
             "The index depends on the sampling cell (paper Fig. 10): the final M for each ratio.");
    }
    // The other indices, per axis.
    Figure others{"indices", {}, 1500, 460};
    for (int a = 0; a < 3; ++a) {
      std::vector<double> time, cols[4];
      for (std::size_t i = 0; i < t.rows.size(); ++i) {
        if (t.rows[i][c_ratio] != main.ratio || t.text[i][c_axis] != kAxisName[a]) continue;
        time.push_back(t.rows[i][c_time]);
        int k = 0;
        for (const char* col : {"lacey", "kramer", "ashton_valentin", "unlike_contacts"})
          cols[k++].push_back(t.rows[i][t.column(col)]);
      }
      const std::string file = std::string("indices_") + kAxisName[a] + ".dat";
      write_plot_data((fig / file).string(), {time, cols[0], cols[1], cols[2], cols[3]},
                      "time_s lacey kramer ashton_valentin unlike");
      others.panels.push_back({std::string("axis ") + kAxisName[a],
                               "time (s)",
                               "index",
                               {{file, "1:2", "Lacey"},
                                {file, "1:3", "Kramer"},
                                {file, "1:4", "Ashton–Valentin"},
                                {file, "1:5", "unlike contacts"}},
                               false,
                               range});
    }
    figure(others,
           "Four indices from the same labels, per axis: three from sampling cells, and the fraction of "
           "unlike contacts, which needs none (docs/ANALYSIS.md says when to prefer which).");
  }

  void surface_section() {
    page.heading("Surface velocity (SPEC §7)");
    if (run.surface.empty()) {
      page.paragraph("This run wrote no surface field.");
      return;
    }
    const SurfaceSummary s = surface_summary(run.surface);
    const SurfaceProfiles& p = s.profiles;
    std::vector<double> x_mm, z_mm;
    for (double v : p.x) x_mm.push_back(v * 1e3);
    for (double v : p.z) z_mm.push_back(v * 1e3);
    const auto finite = [](const std::vector<double>& v) {
      return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    if (!finite(p.along_x) && !finite(p.along_z)) {  // gnuplot refuses a plot with no point at all
      page.paragraph("No segment on the two lines of the paper's Fig. 4 held a bead of the top layer in the samples "
                     "averaged (" + std::to_string(s.samples) + "): the run is shorter than the averaging window, or "
                     "the bed lies below those lines.");
      return;
    }
    write_plot_data((fig / "profile_x.dat").string(), {x_mm, p.along_x}, "x_mm speed_m_s");
    write_plot_data((fig / "profile_z.dat").string(), {z_mm, p.along_z}, "z_mm speed_m_s");
    char window[128];
    std::snprintf(window, sizeof window, "averaged over rotations %.2f–%.2f (%zu samples)", s.from_rotation,
                  s.to_rotation, s.samples);
    figure({"surface_profiles",
            {{"along x through the middle of z",
              "x (mm)",
              "speed (m/s)",
              {{"profile_x.dat", "1:2", "top layer", "linespoints"}},
              false,
              "set yrange [0:*]"},
             {"along z through the middle of x",
              "z (mm)",
              "speed (m/s)",
              {{"profile_z.dat", "1:2", "top layer", "linespoints"}},
              false,
              "set yrange [0:*]"}},
            1300,
            460},
           std::string("Surface speed of the top layer along the two lines of the paper's Fig. 4, ") + window + ".");
    // The averaged field as a heat map with its mean vectors (the paper's Fig. 3).
    const SurfaceField& g = run.surface.front().field;
    {
      std::ofstream out(fig / "surface_field.dat");
      out.precision(6);
      out << "# z_mm x_mm speed_m_s mean_vz mean_vx\n";
      for (int ix = 0; ix < g.nx; ++ix) {
        for (int iz = 0; iz < g.nz; ++iz) {
          const std::size_t k = static_cast<std::size_t>(iz) * g.nx + ix;
          auto put = [&](double v) { return std::isnan(v) ? std::string("NaN") : format_number(v, 6); };
          out << (g.z0 + (iz + 0.5) * g.dz) * 1e3 << " " << (g.x0 + (ix + 0.5) * g.dx) * 1e3 << " "
              << put(p.mean_speed[k]) << " " << put(s.mean_vz[k]) << " " << put(s.mean_vx[k]) << "\n";
        }
        out << "\n";
      }
    }
    // Arrows scaled so that twice the mean segment speed spans 0.8 of a segment:
    // a single fast stray bead does not shrink them all.
    double mean_speed = 0;
    int filled = 0;
    for (double v : p.mean_speed)
      if (!std::isnan(v)) mean_speed += v, ++filled;
    mean_speed = filled ? mean_speed / filled : 0;
    const double arrow = 0.8 * std::min(g.dx, g.dz) * 1e3 / std::max(1e-9, 2 * mean_speed);
    char body[1400];
    std::snprintf(body, sizeof body,
                  "  reset\n  set title \"top view: mean speed of the top layer (m/s) and mean velocity, %s\"\n"
                  "  set xlabel \"z (mm, along the shaft)\"\n  set ylabel \"x (mm)\"\n  set size ratio -1\n"
                  "  set xrange [%g:%g]\n  set yrange [%g:%g]\n"
                  "  set palette rgb 33,13,10\n  set cbrange [0:*]\n"
                  "  plot \"surface_field.dat\" using 1:2:3 with image notitle, \\\n"
                  "       \"surface_field.dat\" using 1:2:($4*%g):($5*%g) with vectors head size 0.6,20 lc rgb "
                  "\"black\" notitle\n",
                  window, g.z0 * 1e3, (g.z0 + g.nz * g.dz) * 1e3, g.x0 * 1e3, (g.x0 + g.nx * g.dx) * 1e3, arrow, arrow);
    render_script(fig.string(), "surface_field", body, 1300, 720);
    page.figure((fig / "surface_field.png").string(),
                "The averaged surface field: segments of the 27 × 52 top view coloured by the mean speed of their "
                "top layer, arrows the mean in-plane velocity.",
                "surface_field.svg");
    page.table(
        {"highest segment speed (m/s)", "central speed (m/s)", "window (rotations)", "samples"},
        {{format_number(p.highest), format_number(p.central),
          format_number(s.from_rotation, 3) + " – " + format_number(s.to_rotation, 3), std::to_string(s.samples)}});
  }

  void loads_section() {
    const int b = blade_body(model);
    page.heading("Torque and power");
    if (b < 0) {
      page.paragraph("No body turns in this case.");
      return;
    }
    const std::string name = model.bodies[b].name;
    const CsvTable& t = run.series;
    const int ct = t.column("time_s"), cq = t.column(name + "_torque_Nm"), cp = t.column(name + "_power_W"),
              ce = t.column("kinetic_energy_J");
    if (ct < 0 || cq < 0 || cp < 0) {
      page.paragraph("series.csv has no torque column for body " + html_escape(name) + ".");
      return;
    }
    std::vector<double> time, torque, power, energy;
    for (const auto& row : t.rows) {
      time.push_back(row[ct]);
      torque.push_back(row[cq]);
      power.push_back(row[cp]);
      energy.push_back(ce >= 0 ? row[ce] : std::nan(""));
    }
    write_plot_data((fig / "loads.dat").string(), {time, torque, power, energy},
                    "time_s torque_Nm power_W kinetic_energy_J");
    figure({"torque_power",
            {{"blade torque", "time (s)", "torque (N·m)", {{"loads.dat", "1:2", name}}, false, ""},
             {"blade power", "time (s)", "power (W)", {{"loads.dat", "1:3", name}}, false, ""},
             {"kinetic energy of the beads", "time (s)", "energy (J)", {{"loads.dat", "1:4", "beads"}}, false, ""}},
            1500,
            420},
           "The torque the blade exerts on the powder about its axis, its power τ·ω, and the beads' kinetic energy.");
    // Means over the last full rotation (or everything after the ramp).
    const double end = time.empty() ? 0 : time.back();
    const double from = last_rotation_start(model.bodies[b].motion, end);
    const double mean_torque = mean_after(t, name + "_torque_Nm", from),
                 mean_power = mean_after(t, name + "_power_W", from);
    page.table({"window (s)", "mean torque (N·m)", "mean power (W)"},
               {{format_number(from, 4) + " – " + format_number(end, 4), format_number(mean_torque),
                 format_number(mean_power)}});
  }

  void pictures_section(int pictures, const std::vector<double>& times) {
    const std::vector<fs::path> snaps = snapshots_of(run.dir);
    page.heading("Mixing states");
    if (snaps.empty() || pictures <= 0 || !fs::exists(fs::path(run.dir) / "labels.bin")) {
      page.paragraph("No snapshots or labels to draw.");
      return;
    }
    const BedLabels labels = read_labels((fs::path(run.dir) / "labels.bin").string());
    std::vector<std::size_t> chosen;
    const std::size_t n = snaps.size();
    if (!times.empty()) {
      // The snapshot nearest each requested time (its step from the file name).
      for (double t : times) {
        std::size_t best = 0;
        double best_gap = 1e300;
        for (std::size_t s = 0; s < n; ++s) {
          const double ts = std::strtod(snaps[s].stem().string().substr(9).c_str(), nullptr) * model.time_step;
          if (std::fabs(ts - t) < best_gap) best_gap = std::fabs(ts - t), best = s;
        }
        if (std::find(chosen.begin(), chosen.end(), best) == chosen.end()) chosen.push_back(best);
      }
    } else {
      const std::size_t k = std::min<std::size_t>(n, pictures);
      for (std::size_t i = 0; i < k; ++i) {
        const std::size_t s = k == 1 ? n - 1 : (i * (n - 1) + (k - 1) / 2) / (k - 1);
        if (chosen.empty() || chosen.back() != s) chosen.push_back(s);
      }
    }
    Vec3 lo, hi;
    container_box(model, lo, hi);
    for (std::size_t s : chosen) {
      const Snapshot snap = read_snapshot(snaps[s].string());
      BedPictureInput in;
      in.position = snap.position;
      in.radius = snap.radius;
      in.labels.resize(snap.id.size(), 0);
      for (std::size_t i = 0; i < snap.id.size(); ++i)
        if (snap.id[i] < labels.bits.size()) in.labels[i] = labels.bits[snap.id[i]];
      in.lo = lo;
      in.hi = hi;
      char caption[160];
      const double rot = interpolate(main.time, main.rotations, snap.time);
      std::snprintf(caption, sizeof caption, "t = %.3f s, %.2f rotations; ", snap.time, std::isnan(rot) ? 0.0 : rot);
      in.caption = caption;
      const std::vector<ParticleGroup>& groups = run.run_case.particles.groups;
      if (groups.empty()) {
        in.caption += "black: below the median plane, white: above";
      } else {  // a mixture: each bead in its group's colour
        in.group = snap.type;
        for (std::size_t k = 0; k < groups.size(); ++k) {
          in.group_names.push_back(groups[k].name);
          in.caption += std::string(k ? ", " : "") + group_colour_name(k) + ": " + groups[k].name;
        }
      }
      const std::string name = "state_" + snaps[s].stem().string().substr(9) + ".png";
      draw_bed_picture((fig / name).string(), in);
      page.figure((fig / name).string(), "Mixing state at " + in.caption);
    }
  }

  void performance_section() {
    page.heading("Performance");
    const nlohmann::json& s = run.summary;
    page.table(
        {"threads", "steps", "wall time (s)", "particle-steps/s", "neighbor rebuilds", "largest overlap (d)", "leaks"},
        {{text_of(s, "threads"), text_of(s, "steps"), text_of(s, "wall_time_s"),
          text_of(s, "particle_steps_per_second"), text_of(s, "neighbor_rebuilds"), text_of(s, "max_overlap_fraction"),
          text_of(s, "leaks")}});
    if (s.contains("phase_seconds") && s["phase_seconds"].is_object()) {
      std::vector<std::vector<std::string>> rows;
      double total = 0;
      for (const auto& [k, v] : s["phase_seconds"].items()) total += v.get<double>();
      for (const auto& [k, v] : s["phase_seconds"].items())
        rows.push_back(
            {k, format_number(v.get<double>()), format_number(total > 0 ? 100 * v.get<double>() / total : 0, 3)});
      page.table({"phase", "seconds", "%"}, rows);
    }
  }
};

}  // namespace

std::string format_number(double v, int digits) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string write_run_report(const RunData& run, const RunReportOptions& options) {
  const fs::path fig = options.figure_dir.empty() ? fs::path(run.dir) / "report" : fs::path(options.figure_dir);
  fs::create_directories(fig);
  Report r{run, fig, HtmlPage("blendem report: " + run.run_case.name), run.run_case.model, {}};
  const std::vector<double> ratios = mixing_ratios(run.mixing);
  if (!ratios.empty()) r.main = lacey_curve(run.mixing, ratios.front());
  r.page.paragraph("Run folder <code>" + html_escape(fs::absolute(run.dir).string()) + "</code>, blendem " +
                   html_escape(text_of(run.summary, "version")) +
                   ". Figures, their data and gnuplot scripts are in <code>" + html_escape(fig.string()) + "</code>.");
  r.case_section();
  r.mixing_section();
  if (!r.main.time.empty()) mixture_section(r.page, r.fig, run, r.main.ratio);
  r.surface_section();
  r.loads_section();
  r.pictures_section(options.pictures, options.picture_times);
  r.performance_section();
  {
    std::ifstream in(fs::path(run.dir) / "case.toml");
    std::stringstream text;
    text << in.rdbuf();
    r.page.heading("The case file");
    r.page.preformatted(text.str());
  }
  const std::string html = options.html_file.empty() ? (fs::path(run.dir) / "report.html").string() : options.html_file;
  write_file_atomically(html, [&](std::ostream& out) { out << r.page.finish(); });
  return html;
}

}  // namespace blendem

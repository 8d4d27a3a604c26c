#include "blendem/report/run_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "blendem/core/constants.hpp"
#include "blendem/core/input_error.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

nlohmann::json read_json(const fs::path& path, bool required) {
  std::ifstream in(path);
  if (!in) {
    if (required) throw InputError(path.string() + ": missing (is this a blendem run folder?)");
    return nullptr;
  }
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw InputError(path.string() + ": not valid JSON");
  return j;
}

}  // namespace

RunData read_run(const std::string& dir) {
  RunData r;
  r.dir = dir;
  const fs::path d(dir);
  if (!fs::is_directory(d)) throw InputError(dir + ": not a folder");
  CaseLoadOptions options;
  options.mesh_dir = (d / "meshes").string();
  options.bake = false;
  if (!fs::exists(d / "case.toml"))
    throw InputError((d / "case.toml").string() + ": missing (is this a blendem run folder?)");
  r.run_case = load_case((d / "case.toml").string(), options);
  r.summary = read_json(d / "summary.json", true);
  r.fill = read_json(d / "fill.json", false);
  r.series = read_csv((d / "series.csv").string());
  if (fs::exists(d / "mixing.csv")) r.mixing = read_csv((d / "mixing.csv").string());
  if (fs::exists(d / "surface.csv")) {
    const SurfaceSettings& s = r.run_case.analysis.surface;
    Vec3 lo, hi;
    container_box(r.run_case.model, lo, hi);
    SurfaceField grid;
    grid.nx = s.cells_x;
    grid.nz = s.cells_z;
    grid.x0 = lo.x;
    grid.z0 = lo.z;
    grid.dx = (hi.x - lo.x) / s.cells_x;
    grid.dz = (hi.z - lo.z) / s.cells_z;
    r.surface = read_surface_series((d / "surface.csv").string(), grid);
  }
  return r;
}

std::vector<double> mixing_ratios(const CsvTable& mixing) {
  std::vector<double> out;
  const int c = mixing.column("ratio");
  if (c < 0) return out;
  for (const auto& row : mixing.rows)
    if (std::find(out.begin(), out.end(), row[c]) == out.end()) out.push_back(row[c]);
  return out;
}

LaceyCurve lacey_curve(const CsvTable& mixing, double ratio) {
  LaceyCurve curve;
  curve.ratio = ratio;
  const int t = mixing.column("time_s"), rot = mixing.column("rotations"), axis = mixing.column("axis"),
            rat = mixing.column("ratio"), side = mixing.column("cell_side_m"), m = mixing.column("lacey"),
            se = mixing.column("lacey_std_error");
  if (t < 0 || axis < 0 || rat < 0 || m < 0) return curve;
  static const char* kAxis[] = {"x", "y", "z", "mean"};
  for (std::size_t i = 0; i < mixing.rows.size(); ++i) {
    const auto& row = mixing.rows[i];
    if (row[rat] != ratio) continue;
    const std::string& a = mixing.text[i][axis];
    if (a == "x") {
      curve.time.push_back(row[t]);
      curve.rotations.push_back(rot >= 0 ? row[rot] : 0);
      curve.side = row[side];
    }
    for (int k = 0; k < 4; ++k)
      if (a == kAxis[k] && curve.m[k].size() < curve.time.size()) {
        curve.m[k].push_back(row[m]);
        curve.std_error[k].push_back(se >= 0 ? row[se] : std::nan(""));
      }
  }
  for (int k = 0; k < 4; ++k) {
    curve.m[k].resize(curve.time.size(), std::nan(""));
    curve.std_error[k].resize(curve.time.size(), std::nan(""));
  }
  return curve;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0) {
  // Times read back from CSV carry 8 digits: snap x0 onto an end within that.
  if (!x.empty()) {
    const double tol = 1e-7 * (std::fabs(x.back()) + 1e-30);
    if (x0 > x.back() && x0 - x.back() <= tol) x0 = x.back();
    if (x0 < x.front() && x.front() - x0 <= tol) x0 = x.front();
  }
  for (std::size_t i = 1; i < x.size() && i < y.size(); ++i)
    if (x[i - 1] <= x0 && x0 <= x[i]) {
      const double span = x[i] - x[i - 1];
      return span > 0 ? y[i - 1] + (y[i] - y[i - 1]) * (x0 - x[i - 1]) / span : y[i];
    }
  return std::nan("");
}

SurfaceSummary surface_summary(const std::vector<SurfaceSample>& samples) {
  SurfaceSummary s;
  if (samples.empty()) return s;
  const double last = samples.back().rotations;
  std::vector<SurfaceField> window;
  s.to_rotation = last;
  s.from_rotation = last >= 1 ? last - 1 : 0;
  for (const SurfaceSample& x : samples) {
    const bool in = last >= 1 ? x.rotations >= last - 1 - 1e-9 : x.time > 0;
    if (in) window.push_back(x.field);
  }
  if (window.empty()) window.push_back(samples.back().field);
  s.samples = window.size();
  s.profiles = average_profiles(window);
  const std::size_t cells = window.front().count.size();
  s.mean_vx.assign(cells, 0);
  s.mean_vz.assign(cells, 0);
  std::vector<int> n(cells, 0);
  for (const SurfaceField& f : window)
    for (std::size_t k = 0; k < cells; ++k)
      if (f.count[k] > 0) {
        s.mean_vx[k] += f.vx[k];
        s.mean_vz[k] += f.vz[k];
        ++n[k];
      }
  for (std::size_t k = 0; k < cells; ++k) {
    s.mean_vx[k] = n[k] ? s.mean_vx[k] / n[k] : std::nan("");
    s.mean_vz[k] = n[k] ? s.mean_vz[k] / n[k] : std::nan("");
  }
  return s;
}

double last_rotation_start(const RotationMotion& m, double end) {
  const double period = m.speed != 0 ? 2 * kPi / std::fabs(m.speed) : 0;
  const double spun_up = m.start_time + m.ramp_time;
  return period > 0 && end - period >= spun_up ? end - period : spun_up;
}

double mean_after(const CsvTable& series, const std::string& column, double from) {
  const int ct = series.column("time_s"), c = series.column(column);
  if (ct < 0 || c < 0) return std::nan("");
  double sum = 0;
  int n = 0;
  for (const auto& row : series.rows)
    if (row[ct] > from) sum += row[c], ++n;
  return n ? sum / n : std::nan("");
}

int blade_body(const Model& model) {
  for (std::size_t b = 0; b < model.bodies.size(); ++b)
    if (model.bodies[b].motion.enabled) return static_cast<int>(b);
  return -1;
}

}  // namespace blendem

#include "blendem/app/fill_phase.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

#include "blendem/fill/bed_report.hpp"
#include "blendem/fill/median_labels.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/core/atomic_file.hpp"
#include "blendem/io/labels_file.hpp"
#include "blendem/integrate/leaks.hpp"

namespace fs = std::filesystem;

namespace blendem {

nlohmann::json prepare_bed(const Case& c, State& state, const std::string& out_dir, BedLabels& out_labels) {
  nlohmann::json j;
  const Model& model = c.model;
  if (c.fill.settle) {
    spdlog::info("settling {} beads with the bodies at rest, until the kinetic energy per bead is below "
                 "½·m·({:.3g} mm/s)² (at most {:.3g} s)",
                 state.particles.size(), c.fill.rest_speed * 1e3, c.fill.max_time);
    const auto start = std::chrono::steady_clock::now();
    double next_log = 0;
    const SettleReport r = settle_bed(model, state, c.fill, [&](const SettleReport& p) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (wall >= next_log || p.at_rest) {
        spdlog::info("settling: t = {:.3f} s, rest speed {:.3g} mm/s", p.time, p.rest_speed * 1e3);
        next_log = wall + c.output.log_interval;
      }
    });
    if (!r.at_rest)
      throw StepFault("the bed did not come to rest within fill.max_time = " + std::to_string(c.fill.max_time) +
                      " s (rest speed " + std::to_string(r.rest_speed * 1e3) + " mm/s, limit " +
                      std::to_string(c.fill.rest_speed * 1e3) + " mm/s); raise fill.max_time or fill.rest_speed");
    j["settle"] = {{"time_s", r.time}, {"steps", r.steps}, {"rest_speed_m_per_s", r.rest_speed}};
    spdlog::info("the bed is at rest after {:.3f} s of settling ({} steps)", r.time, r.steps);
  }
  initialize(model, state);  // forces, contacts and poses at t = 0 for the checks below
  const BedReport bed = bed_report(model, state, c.bead_diameter);
  const BedLabels labels = label_by_median(state.particles);
  const std::size_t leaks = count_leaks(model, state);
  j["bed_height_m"] = bed.bed_height;
  j["free_volume_m3"] = bed.free_volume;
  j["fill_fraction"] = bed.fill_fraction;
  j["solids_fraction"] = bed.solids_fraction;
  j["max_overlap_fraction"] = state.diagnostics.max_overlap_fraction;
  j["leaks"] = leaks;
  j["label_median_planes_m"] = {labels.median[0], labels.median[1], labels.median[2]};
  spdlog::info("bed: height {:.2f} mm, fills {:.1f}% of the free volume ({:.4g} L), solids fraction {:.3f}, largest "
               "overlap {:.3f}% of d, {} leaks; median planes x = {:.2f}, y = {:.2f}, z = {:.2f} mm",
               bed.bed_height * 1e3, bed.fill_fraction * 100, bed.free_volume * 1e3, bed.solids_fraction,
               state.diagnostics.max_overlap_fraction * 100, leaks, labels.median[0] * 1e3, labels.median[1] * 1e3,
               labels.median[2] * 1e3);
  write_labels((fs::path(out_dir) / "labels.bin").string(), labels);
  out_labels = labels;
  write_file_atomically((fs::path(out_dir) / "fill.json").string(), [&](std::ostream& o) { o << j.dump(2) << "\n"; });
  return j;
}

}  // namespace blendem

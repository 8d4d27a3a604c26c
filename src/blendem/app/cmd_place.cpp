// `blendem place`: the placement of a case alone, with the bed's report.
#include <chrono>
#include <cstdio>

#include "blendem/app/commands.hpp"
#include "blendem/fill/bed_report.hpp"
#include "blendem/fill/median_labels.hpp"
#include "blendem/fill/placement.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/io/case_file.hpp"
#include "blendem/io/snapshot.hpp"
#include "blendem/integrate/leaks.hpp"

namespace blendem {

int place_command(const PlaceOptions& options) {
  Case c;
  State state;
  const auto start = std::chrono::steady_clock::now();
  try {
    c = load_case(options.case_file);
    state = place_particles(c.model, c.particles);
  } catch (const InputError& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "blendem: error: %s: %s: %s\n", options.case_file.c_str(), c.particles.groups.empty() ? "particles.count" : "[[particles]]", e.what());
    return kExitBadInput;
  }
  const double placed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  initialize(c.model, state);
  const BedReport bed = bed_report(c.model, state, c.bead_diameter);
  std::printf("placed %zu beads in %.1f s (case and walls included): bed height %.2f mm, fill fraction %.1f%% of "
              "the free volume (%.4g L), solids fraction %.3f below the bed height, largest overlap %.3f%% of d, "
              "%zu leaks\n",
              state.particles.size(), placed, bed.bed_height * 1e3, bed.fill_fraction * 100, bed.free_volume * 1e3,
              bed.solids_fraction, state.diagnostics.max_overlap_fraction * 100, count_leaks(c.model, state));
  if (!options.snapshot_file.empty()) {
    try {
      write_snapshot(options.snapshot_file, state);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "blendem: error: %s\n", e.what());
      return kExitFailure;
    }
    std::printf("snapshot written to %s\n", options.snapshot_file.c_str());
  }
  return kExitOk;
}

}  // namespace blendem

// `blendem bench`: the step on the reference bed, with the time of each phase.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "blendem/analysis/mixing_analysis.hpp"
#include "blendem/app/commands.hpp"
#include "blendem/app/json_file.hpp"
#include "blendem/domain/bisection.hpp"
#include "blendem/core/core_share.hpp"
#include "blendem/core/reduce.hpp"
#include "blendem/core/version.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/io/cache_dir.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/io/case_file.hpp"
#include "blendem/io/checkpoint.hpp"
#include "blendem/io/vtk_output.hpp"
#include "blendem/neighbor/pair_phase_plan.hpp"
#include "blendem/perf/reference_bed.hpp"
#include "blendem/perf/reference_mixer.hpp"

namespace blendem {
namespace {

void log_line(const std::string& s) { std::fprintf(stderr, "bench: %s\n", s.c_str()); }

// The state of a run folder's checkpoint (a settled mixer, say), with its case.
ReferenceBed bed_from_run(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string case_copy = (fs::path(dir) / "case.toml").string();
  if (!fs::exists(case_copy)) throw InputError(dir + ": not a blendem run folder (no case.toml)");
  CaseLoadOptions load;
  load.mesh_dir = (fs::path(dir) / "meshes").string();
  Case c = load_case(case_copy, load);
  ReferenceBed bed;
  bed.model = c.model;
  read_checkpoint((fs::path(dir) / "checkpoint.bin").string(), file_content_hash(case_copy), c.name, bed.state);
  try {
    resume(bed.model, bed.state);
  } catch (const std::invalid_argument& e) {
    throw InputError(dir + "/checkpoint.bin: does not fit the case: " + e.what());
  }
  log_line("the state of " + dir + " at t = " + std::to_string(bed.state.time) + " s (case '" + c.name + "')");
  return bed;
}

// Median wall-clock seconds of `repeats` calls of `work`.
template <class Work>
double median_seconds(int repeats, Work&& work) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    work();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// The bed's beads with Hertz–Mindlin (and a rolling resistance): E and ν of
// a soft DEM glass whose Rayleigh criterion admits Table 1's Δt.
void use_hertz_mindlin(Model& model, RollingModel rolling) {
  MaterialTable& table = model.materials;
  table.contact_model = ContactModel::hertz_mindlin;
  table.clamp_normal = false;
  for (Material& m : table.materials) {
    m.youngs_modulus = m.wall_youngs_modulus = 5e6;
    m.poisson_ratio = m.wall_poisson_ratio = 0.3;
    m.rolling_friction = m.wall_rolling_friction = 0.1;
  }
  table.rolling = rolling;
  model.build_contact_laws();
  log_line(std::string("the beads with Hertz–Mindlin (E = 5 MPa, ν = 0.3)") +
           (rolling == RollingModel::constant ? " and the constant rolling torque (μ_r = 0.1)"
            : rolling == RollingModel::epsd   ? " and the EPSD rolling spring–dashpot (μ_r = 0.1, η_r = 0.3)"
                                              : ""));
}

// What a decomposition of this bed into ranks would hold (domain/bisection.hpp),
// before any MPI: each rank's beads and its ghosts within the list's reach
// (2·R_max + skin) of its box. A step would send a ghost's position, velocity
// and spin out (72 bytes) and take its force and torque back (48 bytes).
constexpr double kGhostBytesPerStep = 72 + 48;

nlohmann::json planned_ranks(const Model& model, const State& state) {
  const ParticleStore& p = state.particles;
  double largest = 0;
  for (double r : p.radius) largest = std::max(largest, r);
  const double halo = 2 * largest + model.neighbor.skin;
  const Box domain{model.domain_min, model.domain_max};
  nlohmann::json out;
  std::printf("  planned ranks         (RCB on counts, ghosts within %.3g mm; bytes a step: 120 a ghost)\n", halo * 1e3);
  for (unsigned ranks : {2u, 8u, 64u, 512u}) {
    if (ranks > p.size()) break;
    const Decomposition d = bisect(p.position, domain, ranks);
    std::vector<std::uint32_t> owner(p.size());
    std::vector<std::size_t> counts(ranks, 0);
    for (std::size_t i = 0; i < p.size(); ++i) ++counts[owner[i] = owner_of(d, p.position[i])];
    const std::vector<std::vector<std::uint32_t>> ghosts = ghosts_of(d, p.position, owner, halo);
    std::size_t total = 0, most = 0, partners = 0;  // partners: the most ranks one rank takes ghosts from
    for (const auto& g : ghosts) {
      total += g.size(), most = std::max(most, g.size());
      std::vector<std::uint32_t> from;
      for (std::uint32_t i : g) from.push_back(owner[i]);
      std::sort(from.begin(), from.end());
      partners = std::max<std::size_t>(partners, std::unique(from.begin(), from.end()) - from.begin());
    }
    const double mean = static_cast<double>(total) / ranks;
    std::printf("    %3u ranks: beads %.0f a rank (imbalance %.3f), ghosts %.0f a rank (most %zu, %.2f of its beads) "
                "from %zu ranks at most, %.3g MB a step from the busiest\n",
                ranks, static_cast<double>(p.size()) / ranks, imbalance(counts), mean, most,
                mean / (static_cast<double>(p.size()) / ranks), partners, most * kGhostBytesPerStep / 1e6);
    out[std::to_string(ranks)] = {{"imbalance", imbalance(counts)},
                                  {"ghosts_mean", mean},
                                  {"ghosts_most", most},
                                  {"partner_ranks_most", partners},
                                  {"halo_bytes_per_step_most", most * kGhostBytesPerStep}};
  }
  return out;
}

}  // namespace

int bench_command(const BenchOptions& options) {
  int threads = 0;
  try {
    threads = apply_thread_count(options.threads);
  } catch (const InputError& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitBadInput;
  }
  const std::string cache = options.cache_dir.empty() ? default_cache_dir() : options.cache_dir;
  const bool mixer = options.bench_case == "mixer";
  // Refused before the bed is built (the mixer's fill takes minutes on a fresh cache).
  if (options.bidisperse && (mixer || !options.from_run.empty())) {
    std::fprintf(stderr, "blendem: error: bench: --bidisperse is a bed of the built-in box, not of the mixer or a run\n");
    return kExitBadInput;
  }
  const std::size_t particles = options.particles ? options.particles : mixer ? 400'000 : 100'000;
  ReferenceBed bed;
  try {
    if (!options.from_run.empty()) {
      bed = bed_from_run(options.from_run);
    } else if (mixer) {
      ReferenceMixer m = reference_mixer(particles, cache, log_line);
      bed.model = std::move(m.model);
      bed.state = std::move(m.state);
    } else {
      bed = reference_bed(particles, cache, log_line, options.bidisperse);
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitBadInput;
  }
  Model& model = bed.model;
  State& state = bed.state;
  if (options.law != "linear") {
    if (!options.from_run.empty()) {
      std::fprintf(stderr, "blendem: error: bench: --law is for the built-in beds; a run folder has its case's law\n");
      return kExitBadInput;
    }
    use_hertz_mindlin(model, options.law == "hertz_mindlin+rolling" ? RollingModel::constant
                             : options.law == "hertz_mindlin+epsd"  ? RollingModel::epsd
                                                                    : RollingModel::none);
  }
  std::uint64_t rebuilds_before = 0;
  double wall = 0;
  CoreShare core_share(threads);
  try {
    if (options.from_run.empty()) initialize(model, state);
    advance(model, state, 10);  // warm the caches and the list
    // A rebuild with the springs live, so that the spring carry holds its
    // working size when the bytes are counted: a bed at rest may not rebuild in
    // the timed steps.
    rebuild_neighbors(model, state);
    state.work.timers = PhaseTimers{};
    rebuilds_before = state.rebuilds;
    const auto start = std::chrono::steady_clock::now();
    core_share.start();
    advance(model, state, static_cast<std::uint64_t>(options.steps));
    core_share.stop();
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } catch (const StepFault& e) {
    // A state that a runtime guard stops (a run folder's case on the edge):
    // no figures, and no JSON, rather than figures of a broken run.
    std::fprintf(stderr, "blendem: error: bench stopped by a runtime guard: %s\n", e.what());
    return kExitFailure;
  }

  const double n = static_cast<double>(state.particles.size());
  const double rate = n * options.steps / wall;
  const double bytes = static_cast<double>(state_bytes(state));
  double wall_bytes = 0;  // the SDF grids, shared by any number of beads
  for (const auto& g : model.grid_store) wall_bytes += static_cast<double>(g->bytes());
  const double coordination = 2.0 * state.diagnostics.contacts / n;  // particle–particle
  const double wall_contacts = state.diagnostics.wall_contacts / n;
  if (options.from_run.empty() && mixer)
    std::printf("blendem %s bench: %zu beads in the reference ribbon mixer at 60 rpm, %d steps, %d threads\n", kVersion,
                state.particles.size(), options.steps, threads);
  else if (options.from_run.empty())
    std::printf("blendem %s bench: %zu beads (box %.1f mm), %d steps, %d threads\n", kVersion, state.particles.size(),
                bed.box_side * 1e3, options.steps, threads);
  else
    std::printf("blendem %s bench: %zu beads from %s, %d steps, %d threads\n", kVersion, state.particles.size(),
                options.from_run.c_str(), options.steps, threads);
  std::printf("  particle-steps/s      %.4g\n", rate);
  std::printf("  ns per particle-step  %.2f\n", 1e9 / rate);
  std::printf("  s per step            %.4g\n", wall / options.steps);
  // Figures taken while other processes ran on the same cores are not the machine's.
  std::printf("  core share            %.2f (the threads' CPU time over the wall time and threads)\n",
              core_share.share());
  if (core_share_judged(threads, usable_cores()) && core_share.share() < kSharedCoresBelow)
    std::fprintf(stderr, "blendem: warning: bench: %s\n", shared_cores_warning(core_share.share(), threads).c_str());
  std::printf("  bytes per particle    %.0f (%.0f with the walls' %.1f MB of SDF grids)\n", bytes / n,
              (bytes + wall_bytes) / n, wall_bytes / 1e6);
  // Where the bytes are: the particle arrays, the list, the springs carried
  // through rebuilds, and the rest (grid, culling, per-block scratch).
  const double part_particles = static_cast<double>(state.particles.bytes()) / n;
  const double part_list = static_cast<double>(state.neighbors.bytes()) / n;
  const double part_carry = static_cast<double>(state.work.spring_carry.bytes()) / n;
  const double part_rest = bytes / n - part_particles - part_list - part_carry;
  std::printf("    of which particles %.0f, neighbor list %.0f, spring carry %.0f, grid and the rest %.0f\n",
              part_particles, part_list, part_carry, part_rest);
  const double slots =
      state.neighbors.slice_start.empty() ? 0.0 : static_cast<double>(state.neighbors.slice_start.back());
  std::printf(
      "  contacts per particle %.2f particle-particle + %.3f wall (listed pairs %.2f a bead, each once; %.2f slots "
      "with padding)\n",
      coordination, wall_contacts, state.neighbors.entry_count() / n, slots / n);
  if (state.neighbors.touch_width.size() == state.neighbors.slice_count()) {
    double past = 0;  // slots in the columns past each slice's touch width
    for (std::size_t s = 0; s < state.neighbors.slice_count(); ++s)
      past += static_cast<double>(state.neighbors.slice_start[s + 1] - state.neighbors.slice_start[s]) -
              static_cast<double>(state.neighbors.touch_width[s]) * kSliceRows;
    std::printf("  slots past the touch width %.2f a bead (apart at the build; skipped while still apart)\n", past / n);
  }
  std::printf("  list rebuilds         %llu\n", static_cast<unsigned long long>(state.rebuilds - rebuilds_before));
  std::size_t fewest = 0, most = 0;
  for (std::size_t k = 0; k < state.neighbors.phase_count(); ++k) {
    const std::size_t blocks = state.neighbors.phase_start[k + 1] - state.neighbors.phase_start[k];
    fewest = k == 0 ? blocks : std::min(fewest, blocks);
    most = std::max(most, blocks);
  }
  std::size_t longest_run = 0;  // blocks a thread takes in a row (pair_phase_plan.hpp)
  for (std::size_t u = 0; u + 1 < state.neighbors.run_start.size(); ++u)
    longest_run = std::max<std::size_t>(longest_run, state.neighbors.run_start[u + 1] - state.neighbors.run_start[u]);
  std::printf("  pair phases           %zu for %zu blocks of %zu rows (%zu to %zu blocks a phase, in runs of %zu)\n",
              state.neighbors.phase_count(), reduce_block_count(state.particles.size()), kReduceBlock, fewest, most,
              longest_run);
  // The plan's own schedule played out for more threads than this machine
  // has: what the pair phase could gain if its blocks were the only limit
  // (planned_makespan: blocks costed by their pairs, each waiting for those
  // it depends on; docs/SCALING.md).
  constexpr unsigned kPlannedWorkers[] = {1, 2, 4, 8, 16, 32, 64};
  nlohmann::json planned;
  std::printf("  planned pair speed-up ");
  for (unsigned workers : kPlannedWorkers) {
    const double speedup = workers / planned_makespan(state.neighbors, workers);
    planned[std::to_string(workers)] = speedup;
    std::printf(" %u: %.2f%s", workers, speedup, workers == kPlannedWorkers[6] ? "" : ",");
  }
  std::printf(" (threads: ×, the plan's schedule alone)\n");
  const nlohmann::json ranks = planned_ranks(model, state);
  nlohmann::json out = {{"version", kVersion},
                        {"particles", state.particles.size()},
                        {"steps", options.steps},
                        {"threads", threads},
                        {"particle_steps_per_s", rate},
                        {"ns_per_particle_step", 1e9 / rate},
                        {"core_share", core_share.share()},
                        {"bytes_per_particle", bytes / n},
                        {"bytes_per_particle_with_walls", (bytes + wall_bytes) / n},
                        {"contacts_per_particle", coordination}};
  out["planned_pair_speedup"] = planned;
  out["planned_ranks"] = ranks;
  out["bytes_per_particle_by_part"] = {
      {"particles", part_particles}, {"neighbor_list", part_list}, {"spring_carry", part_carry}, {"rest", part_rest}};
  std::printf("  phases (s per step, share):\n");
  double phase_total = 0;
  for (double s : state.work.timers.seconds) phase_total += s;
  for (int p = 0; p < kPhaseCount; ++p) {
    const double s = state.work.timers.seconds[p];
    std::printf("    %-26s %.4g  %5.1f%%\n", kPhaseNames[p], s / options.steps, 100 * s / wall);
    out["phase_seconds_per_step"][kPhaseNames[p]] = s / options.steps;
  }
  std::printf("    %-26s %.4g  %5.1f%%\n", "other", (wall - phase_total) / options.steps,
              100 * (wall - phase_total) / wall);
  // Outside the step: one analysis (what a run does every analysis.interval)
  // and one VTK snapshot of the beads, medians of a few.
  const BedLabels labels = label_by_median(state.particles);
  const AnalysisSettings analysis;  // the paper's ratio 247 and 27 × 52 segments
  const double analysis_s = median_seconds(5, [&] {
    const std::vector<MixingRow> rows = mixing_rows(model, state, labels, analysis);
    const SurfaceField field = surface_field_of(model, state, analysis.surface);
    if (rows.empty() || field.count.empty()) std::fprintf(stderr, "bench: empty analysis\n");
  });
  const std::string vtk =
      (std::filesystem::temp_directory_path() / ("blendem-bench-" + std::to_string(::getpid()) + ".vtp")).string();
  const double vtk_s = median_seconds(3, [&] { write_vtk_particles(vtk, state.particles, labels); });
  std::error_code ec;
  std::filesystem::remove(vtk, ec);
  std::printf("  outside the step (median of 5 and 3):\n");
  std::printf("    %-28s %.4g s\n", "analysis (indices, surface)", analysis_s);
  std::printf("    %-28s %.4g s\n", "one VTK snapshot of beads", vtk_s);
  out["analysis_seconds"] = analysis_s;
  out["vtk_snapshot_seconds"] = vtk_s;
  return options.json_file.empty() ? kExitOk : write_json_file(options.json_file, out);
}

}  // namespace blendem

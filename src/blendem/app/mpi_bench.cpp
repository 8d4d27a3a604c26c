// `mpirun -np N blendem bench`: the built-in bed or mixer stepped across the
// ranks (parallel/mpi_ranks.hpp), its rate beside each rank's beads, ghosts,
// pairs, bytes sent a step, seconds in MPI and phases (built with MPI only).
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "blendem/app/json_file.hpp"
#include "blendem/app/mpi_run.hpp"
#include "blendem/core/version.hpp"
#include "blendem/io/cache_dir.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/parallel/mpi_ranks.hpp"
#include "blendem/perf/reference_bed.hpp"
#include "blendem/perf/reference_mixer.hpp"

namespace blendem {
namespace {

void quiet_line(const std::string&) {}
void log_line(const std::string& s) { std::fprintf(stderr, "bench: %s\n", s.c_str()); }

// Every rank's value, on rank 0.
template <class T>
std::vector<T> on_root(T value, MPI_Datatype type) {
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  std::vector<T> all(ranks);
  MPI_Gather(&value, 1, type, all.data(), 1, type, 0, MPI_COMM_WORLD);
  return all;
}

int bench_ranks(const BenchOptions& options, int rank, int ranks) {
  if (!options.from_run.empty() || options.law != "linear" || options.bidisperse) {
    if (rank == 0)
      std::fprintf(stderr, "blendem: error: bench across ranks: the built-in bed or mixer with the linear law only "
                           "(no --from-run, --law or --bidisperse)\n");
    return kExitBadInput;
  }
  const int threads = apply_thread_count(options.threads);
  const std::string cache = options.cache_dir.empty() ? default_cache_dir() : options.cache_dir;
  const bool mixer = options.bench_case == "mixer";
  const std::size_t particles = options.particles ? options.particles : mixer ? 400'000 : 100'000;
  // Rank 0 settles (or reads) the bed and caches it; the others read the cache.
  auto load = [&](void (*log)(const std::string&)) {
    if (!mixer) return reference_bed(particles, cache, log);
    ReferenceMixer m = reference_mixer(particles, cache, log);
    return ReferenceBed{std::move(m.model), std::move(m.state), 0};
  };
  ReferenceBed bed;
  if (rank == 0) bed = load(log_line);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank != 0) bed = load(quiet_line);
  initialize(bed.model, bed.state);
  advance(bed.model, bed.state, 10);  // as `bench` warms the one process
  MpiPart part = split_across(bed.model, bed.state, MPI_COMM_WORLD);
  initialize_across(bed.model, part);
  for (int s = 0; s < 10; ++s) step_across(bed.model, part);
  part.bytes_sent = 0, part.comm_seconds = part.resplit_seconds = 0, part.rebuilds = 0;
  part.mine.state.work.timers = PhaseTimers{};
  MPI_Barrier(MPI_COMM_WORLD);
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < options.steps; ++s) step_across(bed.model, part);
  MPI_Barrier(MPI_COMM_WORLD);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double n = static_cast<double>(bed.state.particles.size());
  const double rate = n * options.steps / wall;
  const ParticleStore& p = part.mine.state.particles;
  const auto owned = on_root<double>(static_cast<double>(p.owned()), MPI_DOUBLE);
  const auto ghosts = on_root<double>(static_cast<double>(p.ghosts), MPI_DOUBLE);
  // The pairs each rank evaluates (its list's), the measure of its share of the pair phase.
  const auto pairs = on_root<double>(static_cast<double>(part.mine.state.neighbors.entry_count()), MPI_DOUBLE);
  const auto sent = on_root<double>(static_cast<double>(part.bytes_sent) / options.steps, MPI_DOUBLE);
  const auto comm = on_root<double>(part.comm_seconds / options.steps, MPI_DOUBLE);
  const auto resplit = on_root<double>(part.resplit_seconds / options.steps, MPI_DOUBLE);
  // Each rank's own work a step, phase by phase: where an imbalance between them comes from.
  std::vector<std::vector<double>> phases;
  for (int k = 0; k < kPhaseCount; ++k)
    phases.push_back(on_root<double>(part.mine.state.work.timers.seconds[k] / options.steps, MPI_DOUBLE));
  if (rank != 0) return kExitOk;
  double most = 0;
  for (double o : owned) most = std::max(most, o);
  std::printf("blendem %s bench: %.0f beads (%s), %d steps, %d ranks × %d threads\n", kVersion, n,
              mixer ? "the reference ribbon mixer at 60 rpm" : "the settled box", options.steps, ranks, threads);
  std::printf("  particle-steps/s      %.4g\n", rate);
  std::printf("  s per step            %.4g\n", wall / options.steps);
  std::printf("  imbalance             %.3f (the most beads a rank over the mean)\n", most / (n / ranks));
  std::printf("  list rebuilds         %llu (each: beads to the ranks whose boxes they entered, the ghosts afresh)\n",
              static_cast<unsigned long long>(part.rebuilds));
  std::printf("  per rank: beads, ghosts, pairs listed, bytes sent a step, s a step in MPI (waits included), s a step "
              "re-splitting\n");
  nlohmann::json out = {{"version", kVersion},     {"particles", n},          {"steps", options.steps},
                        {"ranks", ranks},          {"threads", threads},      {"particle_steps_per_s", rate},
                        {"imbalance", most / (n / ranks)}, {"rebuilds", part.rebuilds}};
  for (int r = 0; r < ranks; ++r) {
    std::printf("    rank %3d  %8.0f  %7.0f  %9.0f  %10.0f  %.3g  %.3g\n", r, owned[r], ghosts[r], pairs[r], sent[r],
                comm[r], resplit[r]);
    nlohmann::json by_phase;
    for (int k = 0; k < kPhaseCount; ++k) by_phase[kPhaseNames[k]] = phases[k][r];
    out["per_rank"].push_back({{"beads", owned[r]},
                               {"phase_seconds_per_step", by_phase},
                               {"ghosts", ghosts[r]},
                               {"pairs_listed", pairs[r]},
                               {"bytes_sent_per_step", sent[r]},
                               {"mpi_seconds_per_step", comm[r]},
                               {"resplit_seconds_per_step", resplit[r]}});
  }
  std::printf("  per rank, s a step:");
  for (int k = 0; k < kPhaseCount; ++k) std::printf("%s%s", k ? ", " : " ", kPhaseNames[k]);
  std::printf("\n");
  for (int r = 0; r < ranks; ++r) {
    std::printf("    rank %3d ", r);
    for (int k = 0; k < kPhaseCount; ++k) std::printf(" %9.3g", phases[k][r]);
    std::printf("\n");
  }
  return options.json_file.empty() ? kExitOk : write_json_file(options.json_file, out);
}

}  // namespace

int bench_across_ranks(const BenchOptions& options) {
  MPI_Init(nullptr, nullptr);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int code = kExitOk;
  try {
    code = bench_ranks(options, rank, ranks);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blendem: error: bench (rank %d): %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, kExitFailure);
  }
  MPI_Finalize();
  return code;
}

}  // namespace blendem

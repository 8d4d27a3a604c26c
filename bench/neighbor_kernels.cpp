// Microbenchmarks of the neighbor list's two costs on a dense bed of Table 1
// beads (the reference bed's lattice, unsettled): a (half) list build over
// the cell grid, and a re-sort of every particle array into the grid's order.
#include <benchmark/benchmark.h>

#include <numeric>
#include <random>

#include "blendem/fill/lattice.hpp"
#include "blendem/neighbor/cell_grid.hpp"
#include "blendem/neighbor/verlet_list.hpp"
#include "blendem/particles/spawn.hpp"

namespace blendem {
namespace {

constexpr double kD = 1.5e-3, kSkin = 0.15e-3;

struct Bed {
  MaterialTable materials;
  ParticleStore particles;
  CellGrid grid;
};

// About `n` beads on the 1.65 mm lattice of issue 6, 50 layers high, their
// array order shuffled (as after a long run without re-sorting).
Bed dense_bed(std::size_t n) {
  Bed bed;
  Material m;
  bed.materials.materials = {m};
  bed.materials.build_pair_laws();
  const double side = std::ceil(std::sqrt(n / 50.0)) * 1.65e-3;
  LatticeSpec spec{{1e-3, 1e-3, 1e-3}, {side, 0.0825, side}, 1.65e-3, 0.07e-3, n, 42};
  std::vector<Vec3> sites = lattice_positions(spec);
  std::shuffle(sites.begin(), sites.end(), std::mt19937_64(7));
  add_particles(bed.particles, bed.materials, 0, sites);
  bed.grid.configure({0, 0, 0}, {side + 2e-3, 0.09, side + 2e-3}, kD + kSkin);
  return bed;
}

void BM_NeighborListBuild(benchmark::State& state) {
  Bed bed = dense_bed(static_cast<std::size_t>(state.range(0)));
  // Cell by cell along the Morton curve, as a run keeps it by re-sorting.
  bed.grid.assign(bed.particles.position);
  const std::vector<std::uint32_t> order = bed.grid.morton_order();
  bed.particles.apply_permutation(order);
  bed.grid.assign(bed.particles.position);
  NeighborList list;
  const SpringCarry no_springs;
  for (auto _ : state) {
    build_neighbor_list(bed.grid, bed.particles.position, bed.particles.radius, kSkin, {}, no_springs, list);
    benchmark::DoNotOptimize(list.neighbors.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_NeighborListBuild)->Arg(100'000)->Unit(benchmark::kMillisecond);

void BM_Resort(benchmark::State& state) {
  Bed bed = dense_bed(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    bed.grid.assign(bed.particles.position);
    const std::vector<std::uint32_t> order = bed.grid.morton_order();  // what a run's re-sort does
    bed.particles.apply_permutation(order);
    state.PauseTiming();
    // Shuffle back so that every iteration sorts the same disorder.
    std::vector<std::uint32_t> back(order.size());
    std::iota(back.begin(), back.end(), 0u);
    std::shuffle(back.begin(), back.end(), std::mt19937_64(7));
    bed.particles.apply_permutation(back);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Resort)->Arg(100'000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace blendem

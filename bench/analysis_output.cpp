// The analysis and output of 1 000 000 beads (issue 6's table): one mixing
// index evaluation (Lacey and the others for three axes at ratio 247, plus the
// unlike-contact index), one surface field, one VTK snapshot. The bed is a
// slightly overlapping cubic lattice of Table 1 beads in the reference mixer's
// box, so that the neighbor list holds ~6 contacts per bead.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "blendem/analysis/mixing_analysis.hpp"
#include "blendem/fill/bed_report.hpp"
#include "blendem/fill/median_labels.hpp"
#include "blendem/fill/lattice.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/io/vtk_output.hpp"
#include "blendem/particles/spawn.hpp"
#include "blendem/walls/shape_builders.hpp"

namespace blendem {
namespace {

struct Bed {
  Model model;
  State state;
  BedLabels labels;
};

const Bed& million_beds() {
  static Bed* bed = [] {
    auto* b = new Bed;
    Material m;
    b->model.materials.materials = {m};
    const Vec3 lo{-0.065, 0, 0}, hi{0.065, 0.135, 0.25};
    const unsigned box = add_body(b->model, "casing", box_interior(lo, hi), lo, hi);
    b->model.bodies[box].is_container = true;
    b->model.domain_min = lo - Vec3{0.003, 0.003, 0.003};
    b->model.domain_max = hi + Vec3{0.003, 0.003, 0.003};
    b->model.build_contact_laws();
    // 87 × 67 × 168 sites of 1.49 mm: 979 272 beads, each just touching six.
    LatticeSpec lattice{{-0.0645, 0.0008, 0.0008}, {0.0645, 0.1, 0.2495}, 1.49e-3, 0, 1'000'000, 1};
    add_particles(b->state.particles, b->model.materials, 0, lattice_positions(lattice));
    initialize(b->model, b->state);
    b->labels = label_by_median(b->state.particles);
    std::printf("bed: %zu beads, %llu contacts\n", b->state.particles.size(),
                static_cast<unsigned long long>(b->state.diagnostics.contacts));
    return b;
  }();
  return *bed;
}

void BM_MixingIndex1M(benchmark::State& s) {
  const Bed& b = million_beds();
  AnalysisSettings settings;
  for (auto _ : s) benchmark::DoNotOptimize(mixing_rows(b.model, b.state, b.labels, settings));
  s.counters["beads"] = static_cast<double>(b.state.particles.size());
}
BENCHMARK(BM_MixingIndex1M)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_SurfaceField1M(benchmark::State& s) {
  const Bed& b = million_beds();
  const SurfaceSettings settings{27, 52, 4.5e-3};
  for (auto _ : s) benchmark::DoNotOptimize(surface_field_of(b.model, b.state, settings));
}
BENCHMARK(BM_SurfaceField1M)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_VtkSnapshot1M(benchmark::State& s) {
  const Bed& b = million_beds();
  const std::string path = (std::filesystem::temp_directory_path() / "blendem_bench_particles.vtp").string();
  for (auto _ : s) write_vtk_particles(path, b.state.particles, b.labels);
  s.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  std::filesystem::remove(path);
}
BENCHMARK(BM_VtkSnapshot1M)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace blendem

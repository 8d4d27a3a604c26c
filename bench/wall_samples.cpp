// A wall from a mesh against an analytic wall: one sample of φ and ∇φ each,
// at points spread over the contact band (so the grid's bricks are not all in
// the cache), for the blade of the reference mixer at Table 1's spacing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "blendem/geometry/ribbon_mixer.hpp"
#include "blendem/geometry/sdf_bake.hpp"
#include "blendem/walls/shape.hpp"

namespace blendem {
namespace {

std::vector<Vec3> band_points(const SdfGridView& g, std::size_t count) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(-0.06, 0.06), y(0.005, 0.125), z(0, 0.25);
  std::vector<Vec3> out;
  while (out.size() < count) {
    const Vec3 r{x(rng), y(rng), z(rng)};
    const double phi = sample_grid(g, r).distance;
    if (phi > 0 && phi < 0.75e-3) out.push_back(r);
  }
  return out;
}

const SdfGrid& blade_grid() {
  static const SdfGrid grid = bake_sdf(build_ribbon_mixer({}).blade, {0.375e-3, 1.5e-3, FreeSide::outside});
  return grid;
}

void BM_GridSampleBlade(benchmark::State& state) {
  const SdfGridView g = blade_grid().view();
  const std::vector<Vec3> points = band_points(g, 1 << 16);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sample_grid(g, points[k++ & (points.size() - 1)]));
  }
}
BENCHMARK(BM_GridSampleBlade);

// The same points in the order of a cell-sorted bead array: neighbours in
// memory are neighbours in space, as in a run.
void BM_GridSampleBladeSorted(benchmark::State& state) {
  const SdfGridView g = blade_grid().view();
  std::vector<Vec3> points = band_points(g, 1 << 16);
  auto cell = [](const Vec3& r) {
    return std::tuple{std::floor(r.z / 3e-3), std::floor(r.y / 3e-3), std::floor(r.x / 3e-3)};
  };
  std::sort(points.begin(), points.end(), [&](const Vec3& a, const Vec3& b) { return cell(a) < cell(b); });
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sample_grid(g, points[k++ & (points.size() - 1)]));
  }
}
BENCHMARK(BM_GridSampleBladeSorted);

void BM_PlaneSample(benchmark::State& state) {
  const Shape plane{ShapeKind::half_space, {0, 0, 0}, {0.6, 0.8, 0}, 0};
  const std::vector<Vec3> points = band_points(blade_grid().view(), 1 << 16);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sample_shape(plane, nullptr, points[k++ & (points.size() - 1)]));
  }
}
BENCHMARK(BM_PlaneSample);

}  // namespace
}  // namespace blendem

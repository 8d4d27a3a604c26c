// Microbenchmarks of the kernels; they measure, they never assert on time.
#include <benchmark/benchmark.h>

#include "blendem/contact/contact_law.hpp"
#include "blendem/contact/damping.hpp"
#include "blendem/walls/shape.hpp"

namespace blendem {
namespace {

void BM_ContactForce(benchmark::State& state) {
  const ContactLaw law{1000, damping_factor_from_restitution(0.9), 0.3, true};
  ContactGeometry g{{0, 1, 0}, 1e-5, {0.01, -0.02, 0.003}, damping_coefficient(law, 2.2e-6)};
  Vec3 spring{};
  for (auto _ : state) {
    ContactForce f = evaluate_contact(law, g, 1e-5, spring);
    benchmark::DoNotOptimize(f);
    g.overlap += 1e-12;
  }
}
BENCHMARK(BM_ContactForce);

void BM_CapsuleSample(benchmark::State& state) {
  const Shape capsule{ShapeKind::capsule, {0, 0, 0}, {0, 0, 0.1}, 0.003};
  Vec3 r{0.004, 0.001, 0.05};
  for (auto _ : state) {
    DistanceSample s = sample_shape(capsule, nullptr, r);
    benchmark::DoNotOptimize(s);
    r.z += 1e-9;
  }
}
BENCHMARK(BM_CapsuleSample);

}  // namespace
}  // namespace blendem

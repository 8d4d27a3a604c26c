// Baking a mesh into a distance field against reading the baked field back
// from the cache (what SdfCache's test no longer times).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "blendem/geometry/mesh_shapes.hpp"
#include "blendem/geometry/sdf_bake.hpp"
#include "blendem/io/sdf_file.hpp"

namespace blendem {
namespace {

const TriangleMesh& sphere() {
  static const TriangleMesh mesh = sphere_mesh({0, 0.01, 0}, 0.02, 5);
  return mesh;
}
const SdfBakeSettings kSettings{0.375e-3, 1.5e-3, FreeSide::outside};

void BM_SdfBakeSphere(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(bake_sdf(sphere(), kSettings));
}
BENCHMARK(BM_SdfBakeSphere)->Unit(benchmark::kMillisecond);

void BM_SdfReadCachedSphere(benchmark::State& state) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("blendem_bench_sdf_" + std::to_string(::getpid()) + ".sdf");
  write_sdf(path.string(), bake_sdf(sphere(), kSettings), sdf_key(sphere(), kSettings));
  for (auto _ : state) benchmark::DoNotOptimize(read_sdf(path.string()));
  std::filesystem::remove(path);
}
BENCHMARK(BM_SdfReadCachedSphere)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace blendem

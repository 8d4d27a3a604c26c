// Baked grids in the cache: the second load is the identical grid, read
// instead of baked; a damaged entry is baked again.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "blendem/geometry/mesh_shapes.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/io/sdf_file.hpp"

namespace blendem {
namespace {

namespace fs = std::filesystem;

// That a read is faster than a bake is the benchmarks' to show
// (BM_SdfBakeSphere against BM_SdfReadCachedSphere); here, that the second
// load is read, not baked, and gives the same grid.
TEST(SdfCache, SecondLoadIsReadFromTheCacheAndIsTheIdenticalGrid) {
  const fs::path cache = fs::temp_directory_path() / ("blendem_sdf_cache_" + std::to_string(::getpid()));
  fs::remove_all(cache);
  const TriangleMesh mesh = sphere_mesh({0, 0.01, 0}, 0.02, 5);
  const SdfBakeSettings s{0.375e-3, 1.5e-3, FreeSide::outside};
  CachedSdf first, second;
  first = load_or_bake_sdf(mesh, s, cache.string());
  EXPECT_FALSE(first.from_cache);
  ASSERT_TRUE(fs::exists(first.path));
  second = load_or_bake_sdf(mesh, s, cache.string());
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(second.path, first.path);
  EXPECT_TRUE(*first.grid == *second.grid);

  // Other settings are another entry.
  SdfBakeSettings other = s;
  other.spacing = 0.5e-3;
  EXPECT_FALSE(load_or_bake_sdf(mesh, other, cache.string()).from_cache);

  // A damaged entry is refused by the reader and baked again.
  {
    std::fstream f(second.path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x5a');
  }
  EXPECT_THROW(read_sdf(second.path), InputError);
  const CachedSdf again = load_or_bake_sdf(mesh, s, cache.string());
  EXPECT_FALSE(again.from_cache);
  EXPECT_TRUE(*again.grid == *first.grid);
  EXPECT_NO_THROW(read_sdf(second.path));
  fs::remove_all(cache);
}

TEST(SdfFile, TruncatedFileIsRefused) {
  const fs::path path = fs::temp_directory_path() / ("blendem_sdf_" + std::to_string(::getpid()) + ".sdf");
  const TriangleMesh mesh = box_mesh({0, 0, 0}, {0.01, 0.01, 0.01});
  const SdfBakeSettings s{0.5e-3, 2e-3, FreeSide::inside};
  write_sdf(path.string(), bake_sdf(mesh, s), sdf_key(mesh, s));
  fs::resize_file(path, fs::file_size(path) - 9);
  EXPECT_THROW(read_sdf(path.string()), InputError);
  fs::remove(path);
}

}  // namespace
}  // namespace blendem

#pragma once
// Baked SDF files (BLNDSDF1, docs/FORMATS.md) and the cache of baked walls:
// a grid is keyed by the mesh's content and the bake settings, so a second
// run of a case reads its walls instead of baking them again.
#include <cstdint>
#include <memory>
#include <string>

#include "blendem/geometry/sdf_bake.hpp"

namespace blendem {

void write_sdf(const std::string& path, const SdfGrid& grid, std::uint64_t key);
// Throws InputError naming the file when it is not a complete, intact SDF file.
SdfGrid read_sdf(const std::string& path, std::uint64_t* key = nullptr);

// The identity of a bake: mesh vertices and faces, settings, format version.
std::uint64_t sdf_key(const TriangleMesh& mesh, const SdfBakeSettings& settings);

struct CachedSdf {
  std::shared_ptr<const SdfGrid> grid;
  bool from_cache = false;
  std::string path;  // the cache file
};

// Reads the grid from `cache_dir`/sdf/<key>.sdf or bakes it and stores it
// there (atomically; a cache that cannot be written only costs the next run
// a bake). An empty cache_dir turns the cache off.
CachedSdf load_or_bake_sdf(const TriangleMesh& mesh, const SdfBakeSettings& settings, const std::string& cache_dir);

}  // namespace blendem

#include "blendem/io/sdf_file.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "blendem/core/atomic_file.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/io/checkpoint.hpp"

namespace blendem {
namespace {

constexpr char kMagic[8] = {'B', 'L', 'N', 'D', 'S', 'D', 'F', '1'};
constexpr std::uint32_t kVersion = 1;

// The fixed part after the magic and version, as stored.
struct Header {
  std::uint64_t key;
  double origin[3];
  double spacing;
  std::int32_t bricks[3];
  std::int32_t reserved;
  double free_value, material_value, beyond_value;
  std::uint64_t index_count, value_count;
};

template <class T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}

// FNV-1a of the header and both arrays, as laid out in the file.
std::uint64_t payload_hash(const Header& h, const SdfGrid& g) {
  std::uint64_t hash = content_hash(&h, sizeof h);
  hash = content_hash(g.brick_index.data(), g.brick_index.size() * sizeof(std::int32_t), hash);
  return content_hash(g.values.data(), g.values.size() * sizeof(float), hash);
}

}  // namespace

void write_sdf(const std::string& path, const SdfGrid& g, std::uint64_t key) {
  Header h{};
  h.key = key;
  h.origin[0] = g.origin.x, h.origin[1] = g.origin.y, h.origin[2] = g.origin.z;
  h.spacing = g.spacing;
  for (int a = 0; a < 3; ++a) h.bricks[a] = g.bricks[a];
  h.free_value = g.free_value, h.material_value = g.material_value, h.beyond_value = g.beyond_value;
  h.index_count = g.brick_index.size(), h.value_count = g.values.size();
  const std::uint64_t hash = payload_hash(h, g);
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out.write(kMagic, sizeof kMagic);
        put(out, kVersion);
        put(out, h);
        out.write(reinterpret_cast<const char*>(g.brick_index.data()),
                  static_cast<std::streamsize>(g.brick_index.size() * sizeof(std::int32_t)));
        out.write(reinterpret_cast<const char*>(g.values.data()),
                  static_cast<std::streamsize>(g.values.size() * sizeof(float)));
        put(out, hash);
      },
      true);
}

SdfGrid read_sdf(const std::string& path, std::uint64_t* key) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the SDF file");
  char magic[8];
  std::uint32_t version = 0;
  Header h{};
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw InputError(path + ": not a blendem SDF file");
  if (!in.read(reinterpret_cast<char*>(&version), sizeof version) || version != kVersion)
    throw InputError(path + ": SDF format version " + std::to_string(version) + ", this blendem reads version " +
                     std::to_string(kVersion));
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h)) throw InputError(path + ": truncated SDF file");
  const std::uint64_t expected_index =
      static_cast<std::uint64_t>(h.bricks[0]) * static_cast<std::uint64_t>(h.bricks[1]) * h.bricks[2];
  if (h.bricks[0] <= 0 || h.bricks[1] <= 0 || h.bricks[2] <= 0 || h.index_count != expected_index ||
      h.value_count % kBrickValues != 0 || !(h.spacing > 0))
    throw InputError(path + ": corrupt SDF header");
  const auto end = in.tellg();
  in.seekg(0, std::ios::end);
  const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(end);
  if (size != static_cast<std::uint64_t>(end) + h.index_count * 4 + h.value_count * 4 + 8)
    throw InputError(path + ": truncated or padded SDF file");
  SdfGrid g;
  g.origin = {h.origin[0], h.origin[1], h.origin[2]};
  g.spacing = h.spacing;
  for (int a = 0; a < 3; ++a) g.bricks[a] = h.bricks[a];
  g.free_value = h.free_value, g.material_value = h.material_value, g.beyond_value = h.beyond_value;
  g.brick_index.resize(h.index_count);
  g.values.resize(h.value_count);
  std::uint64_t stored_hash = 0;
  in.read(reinterpret_cast<char*>(g.brick_index.data()), static_cast<std::streamsize>(h.index_count * 4));
  in.read(reinterpret_cast<char*>(g.values.data()), static_cast<std::streamsize>(h.value_count * 4));
  in.read(reinterpret_cast<char*>(&stored_hash), sizeof stored_hash);
  if (!in) throw InputError(path + ": truncated SDF file");
  if (payload_hash(h, g) != stored_hash) throw InputError(path + ": SDF file checksum mismatch (corrupt)");
  const auto bricks = static_cast<std::int64_t>(h.value_count / kBrickValues);
  for (std::int32_t b : g.brick_index)
    if (b >= bricks || (b < 0 && b != kFreeTile && b != kMaterialTile)) throw InputError(path + ": corrupt brick index");
  if (key) *key = h.key;
  return g;
}

std::uint64_t sdf_key(const TriangleMesh& mesh, const SdfBakeSettings& s) {
  std::uint64_t h = content_hash(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3));
  h = content_hash(mesh.faces.data(), mesh.faces.size() * sizeof(mesh.faces[0]), h);
  const int side = s.free_side == FreeSide::inside ? 1 : 0;
  const double numbers[2] = {s.spacing, s.band};
  h = content_hash(numbers, sizeof numbers, h);
  h = content_hash(&side, sizeof side, h);
  return content_hash(&kVersion, sizeof kVersion, h);
}

CachedSdf load_or_bake_sdf(const TriangleMesh& mesh, const SdfBakeSettings& settings, const std::string& cache_dir) {
  namespace fs = std::filesystem;
  CachedSdf out;
  const std::uint64_t key = sdf_key(mesh, settings);
  if (!cache_dir.empty()) {
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.sdf", static_cast<unsigned long long>(key));
    out.path = (fs::path(cache_dir) / "sdf" / name).string();
    std::error_code ec;
    if (fs::exists(out.path, ec)) {
      try {
        std::uint64_t stored_key = 0;
        SdfGrid g = read_sdf(out.path, &stored_key);
        if (stored_key == key) {
          out.grid = std::make_shared<const SdfGrid>(std::move(g));
          out.from_cache = true;
          return out;
        }
      } catch (const InputError&) {
        // A damaged cache entry is baked again and replaced.
      }
    }
  }
  auto grid = std::make_shared<const SdfGrid>(bake_sdf(mesh, settings));
  out.grid = grid;
  if (!out.path.empty()) {
    std::error_code ec;
    fs::create_directories(fs::path(out.path).parent_path(), ec);
    try {
      write_sdf(out.path, *grid, key);
    } catch (const std::exception&) {
      out.path.clear();  // not cached; the run goes on with the baked grid
    }
  }
  return out;
}

}  // namespace blendem

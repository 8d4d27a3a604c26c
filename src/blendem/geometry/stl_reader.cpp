#include "blendem/geometry/stl_reader.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "blendem/core/input_error.hpp"

namespace blendem {
namespace {

struct VertexKey {
  double x, y, z;
  bool operator==(const VertexKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct VertexHash {
  std::size_t operator()(const VertexKey& k) const {
    std::uint64_t h[3];
    std::memcpy(&h[0], &k.x, 8);
    std::memcpy(&h[1], &k.y, 8);
    std::memcpy(&h[2], &k.z, 8);
    return h[0] * 0x9E3779B97F4A7C15ull ^ (h[1] + 0x632BE59BD9B4E019ull) * 31 ^ h[2];
  }
};

class MeshBuilder {
 public:
  MeshBuilder(std::string path, double scale) : path_(std::move(path)), scale_(scale) {}
  void add_triangle(const Vec3 (&v)[3], const std::string& where) {
    std::array<std::uint32_t, 3> face{};
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(v[k].x) || !std::isfinite(v[k].y) || !std::isfinite(v[k].z))
        throw InputError(path_ + where + ": a vertex coordinate is not a finite number");
      const VertexKey key{v[k].x, v[k].y, v[k].z};
      auto [it, inserted] = index_.try_emplace(key, static_cast<std::uint32_t>(mesh_.vertices.size()));
      if (inserted) mesh_.vertices.push_back(scale_ * v[k]);
      face[k] = it->second;
    }
    mesh_.faces.push_back(face);
  }
  TriangleMesh take() {
    if (mesh_.faces.empty()) throw InputError(path_ + ": the mesh has no triangles");
    return std::move(mesh_);
  }

 private:
  std::string path_;
  double scale_;
  TriangleMesh mesh_;
  std::unordered_map<VertexKey, std::uint32_t, VertexHash> index_;
};

TriangleMesh read_binary(const std::string& path, const std::string& bytes, double scale) {
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  MeshBuilder builder(path, scale);
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* rec = bytes.data() + 84 + 50 * static_cast<std::size_t>(t);
    float f[12];
    std::memcpy(f, rec, sizeof f);
    const Vec3 v[3] = {{f[3], f[4], f[5]}, {f[6], f[7], f[8]}, {f[9], f[10], f[11]}};
    builder.add_triangle(v, " (triangle " + std::to_string(t + 1) + ")");
  }
  return builder.take();
}

TriangleMesh read_ascii(const std::string& path, const std::string& text, double scale) {
  std::istringstream in(text);
  MeshBuilder builder(path, scale);
  std::string line;
  int line_no = 0, corners = 0;
  Vec3 v[3];
  bool in_solid = false, ended = false;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream words(line);
    std::string word;
    if (!(words >> word)) continue;
    const std::string where = ':' + std::to_string(line_no);
    if (word == "solid") {
      in_solid = true;
    } else if (word == "vertex") {
      if (!in_solid || corners >= 3) throw InputError(path + where + ": unexpected 'vertex'");
      if (!(words >> v[corners].x >> v[corners].y >> v[corners].z))
        throw InputError(path + where + ": 'vertex' needs three numbers");
      ++corners;
    } else if (word == "endloop") {
      if (corners != 3) throw InputError(path + where + ": a facet needs exactly three vertices");
      builder.add_triangle(v, where);
      corners = 0;
    } else if (word == "endsolid") {
      ended = true;
      break;
    } else if (word != "facet" && word != "outer" && word != "endfacet") {
      throw InputError(path + where + ": unexpected '" + word.substr(0, 40) + "' in an ASCII STL");
    }
  }
  if (!ended) throw InputError(path + ": truncated ASCII STL (no 'endsolid')");
  return builder.take();
}

}  // namespace

TriangleMesh read_stl(const std::string& path, double metres_per_unit) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::directory) throw InputError(path + ": is a folder, not a mesh");
  if (!ec && status.type() != std::filesystem::file_type::regular && std::filesystem::exists(status))
    throw InputError(path + ": is not a regular file (a device, a pipe or a socket); give an STL file");
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxMeshFileBytes)
    throw InputError(path + ": is " + std::to_string(size) + " bytes; a mesh file has at most " +
                     std::to_string(kMaxMeshFileBytes) + " (" + std::to_string(kMaxMeshFileBytes / 50) +
                     " binary triangles: a wall needs far fewer; decimate it in the CAD export)");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": cannot open the mesh");
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string bytes = buffer.str();
  if (bytes.empty()) throw InputError(path + ": empty mesh file");
  // Binary when the size matches the triangle count; ASCII files start with
  // "solid", but so do some binary headers.
  if (bytes.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (84 + 50ull * count == bytes.size()) return read_binary(path, bytes, metres_per_unit);
  }
  if (bytes.compare(0, 5, "solid") == 0 && bytes.find('\0') == std::string::npos)
    return read_ascii(path, bytes, metres_per_unit);
  if (bytes.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    throw InputError(path + ": truncated or corrupt binary STL (" + std::to_string(count) + " triangles declared, " +
                     std::to_string(bytes.size()) + " bytes instead of " + std::to_string(84 + 50ull * count) + ")");
  }
  throw InputError(path + ": not an STL file");
}

TriangleMesh load_wall_mesh(const std::string& path, double metres_per_unit, const std::string& unit_name) {
  TriangleMesh mesh = read_stl(path, metres_per_unit);
  const double size = norm(mesh.bounds_max() - mesh.bounds_min());
  if (size < 1e-4 || size > 100) {
    std::ostringstream out;
    out.precision(3);
    out << path << ": the mesh is " << size << " m across with unit = \"" << unit_name
        << "\"; is the unit right? (expected between 0.1 mm and 100 m)";
    throw InputError(out.str());
  }
  // Degenerate: below 10⁻¹² of the mean triangle area (or a repeated vertex).
  const MeshReport r = inspect_mesh(mesh, 1e-12 * mesh.area() / mesh.faces.size());
  if (r.degenerate_faces)
    throw InputError(path + ": " + std::to_string(r.degenerate_faces) +
                     " degenerate triangles (zero area or a repeated vertex); clean the mesh in the CAD export");
  if (r.boundary_edges)
    throw InputError(path + ": the mesh is not closed (" + std::to_string(r.boundary_edges) +
                     " edges belong to one triangle only); a wall mesh must be watertight");
  if (r.non_manifold_edges)
    throw InputError(path + ": " + std::to_string(r.non_manifold_edges) +
                     " edges are shared by more than two triangles (non-manifold)");
  if (r.inconsistent_edges)
    throw InputError(path + ": inconsistent orientation: " + std::to_string(r.inconsistent_edges) +
                     " edges join triangles that face opposite ways (flipped triangles)");
  if (r.inside_out) throw InputError(path + ": every triangle faces inwards (negative volume); flip the mesh");
  // Closed and consistent, yet enclosing nothing: a sheet folded onto itself
  // or two copies of one surface back to back, with no inside to keep beads in or out.
  if (mesh.volume() <= kFlatMeshVolume * size * size * size) {
    std::ostringstream out;
    out.precision(3);
    out << path << ": the mesh encloses no volume (" << mesh.volume() << " m³ within a box " << size
        << " m across): a wall mesh must be the surface of a solid";
    throw InputError(out.str());
  }
  return mesh;
}

}  // namespace blendem

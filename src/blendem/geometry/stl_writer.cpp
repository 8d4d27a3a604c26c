#include "blendem/geometry/stl_writer.hpp"

#include <cstring>

#include "blendem/core/atomic_file.hpp"

namespace blendem {

void write_stl_binary(const std::string& path, const TriangleMesh& mesh, double units_per_metre) {
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        char header[80] = {};
        std::strncpy(header, "blendem binary STL", sizeof header - 1);
        out.write(header, 80);
        const auto count = static_cast<std::uint32_t>(mesh.faces.size());
        out.write(reinterpret_cast<const char*>(&count), 4);
        for (const auto& f : mesh.faces) {
          const Vec3 a = mesh.vertices[f[0]], b = mesh.vertices[f[1]], c = mesh.vertices[f[2]];
          Vec3 n = cross(b - a, c - a);
          const double len = norm(n);
          if (len > 0) n = (1.0 / len) * n;
          float rec[12] = {float(n.x), float(n.y), float(n.z)};
          const Vec3 corners[3] = {a, b, c};
          for (int k = 0; k < 3; ++k) {
            rec[3 + 3 * k] = float(units_per_metre * corners[k].x);
            rec[4 + 3 * k] = float(units_per_metre * corners[k].y);
            rec[5 + 3 * k] = float(units_per_metre * corners[k].z);
          }
          out.write(reinterpret_cast<const char*>(rec), sizeof rec);
          const std::uint16_t attribute = 0;
          out.write(reinterpret_cast<const char*>(&attribute), 2);
        }
      },
      true);
}

}  // namespace blendem

#pragma once
// Writing a TriangleMesh as binary STL (coordinates in the given unit).
#include <string>

#include "blendem/geometry/triangle_mesh.hpp"

namespace blendem {

void write_stl_binary(const std::string& path, const TriangleMesh& mesh, double units_per_metre = 1.0);

}  // namespace blendem

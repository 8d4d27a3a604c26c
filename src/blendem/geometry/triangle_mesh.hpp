#pragma once
// A triangle mesh as read from a CAD export: shared vertices and index
// triples, in metres after the case's unit is applied.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "blendem/core/vec3.hpp"

namespace blendem {

struct TriangleMesh {
  std::vector<Vec3> vertices;                      // m
  std::vector<std::array<std::uint32_t, 3>> faces;  // counter-clockwise seen from outside

  Vec3 bounds_min() const;
  Vec3 bounds_max() const;
  double volume() const;  // m³, signed: positive for outward-facing triangles
  double area() const;    // m²
};

// What is wrong with a mesh as a wall: each check has its own clear message.
struct MeshReport {
  std::size_t boundary_edges = 0;       // edges used by one triangle only: the mesh is not closed
  std::size_t non_manifold_edges = 0;   // edges used by more than two triangles
  std::size_t inconsistent_edges = 0;   // neighbours whose orientations disagree (a flipped triangle)
  std::size_t degenerate_faces = 0;     // zero area or repeated vertex
  bool inside_out = false;              // closed and consistent, but the volume is negative
};

MeshReport inspect_mesh(const TriangleMesh& mesh, double degenerate_area);

}  // namespace blendem

#pragma once
// Orthographic drawings of meshes in PNG (cairo): solid parts shaded, with
// the painter's algorithm, and outline parts as their feature edges.
#include <string>
#include <vector>

#include "blendem/geometry/triangle_mesh.hpp"

namespace blendem {

enum class ViewAxis { front, top, side };  // looking along −z, −y, −x

struct DrawnMesh {
  const TriangleMesh* mesh;
  double rgb[3];
  bool outline;  // feature edges only (a casing that would hide the blade)
};

struct DrawingPanel {
  ViewAxis view;
  std::string title;
};

// Panels side by side, a common scale (pixels per metre chosen to fit).
// Throws std::runtime_error naming the file when it cannot be written.
void draw_meshes_png(const std::string& path, const std::vector<DrawnMesh>& meshes,
                     const std::vector<DrawingPanel>& panels, const std::string& caption, int panel_pixels = 520);

}  // namespace blendem

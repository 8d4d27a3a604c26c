#include "blendem/render/mesh_drawing.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace blendem {
namespace {

// Screen coordinates (right, up) and depth (towards the viewer) of a point.
struct Projected {
  double u, v, depth;
};

Projected project(Vec3 p, ViewAxis view) {
  switch (view) {
    case ViewAxis::front: return {p.x, p.y, p.z};
    case ViewAxis::top: return {p.x, -p.z, p.y};
    case ViewAxis::side: return {-p.z, p.y, p.x};
  }
  return {};
}

Vec3 towards_viewer(ViewAxis view) {
  return view == ViewAxis::front ? Vec3{0, 0, 1} : view == ViewAxis::top ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
}

Vec3 face_normal(const TriangleMesh& m, const std::array<std::uint32_t, 3>& f) {
  const Vec3 n = cross(m.vertices[f[1]] - m.vertices[f[0]], m.vertices[f[2]] - m.vertices[f[0]]);
  const double len = norm(n);
  return len > 0 ? (1.0 / len) * n : n;
}

// Edges whose two faces meet at more than 20°, and boundary edges.
std::vector<std::pair<std::uint32_t, std::uint32_t>> feature_edges(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> faces_of;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) faces_of[std::minmax(m.faces[f][k], m.faces[f][(k + 1) % 3])].push_back(f);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const auto& [edge, faces] : faces_of)
    if (faces.size() != 2 || dot(face_normal(m, m.faces[faces[0]]), face_normal(m, m.faces[faces[1]])) < 0.94)
      out.push_back(edge);
  return out;
}

}  // namespace

void draw_meshes_png(const std::string& path, const std::vector<DrawnMesh>& meshes,
                     const std::vector<DrawingPanel>& panels, const std::string& caption, int panel_pixels) {
  const int margin = 36, title_h = 28, caption_h = 30;
  const int width = static_cast<int>(panels.size()) * (panel_pixels + margin) + margin;
  const int height = panel_pixels + 2 * margin + title_h + caption_h;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  // One scale for every panel: the largest extent of any view.
  double extent = 0;
  std::vector<std::array<double, 4>> boxes;  // per panel: u_min, u_max, v_min, v_max
  for (const DrawingPanel& panel : panels) {
    std::array<double, 4> b{1e300, -1e300, 1e300, -1e300};
    for (const DrawnMesh& d : meshes)
      for (const Vec3& v : d.mesh->vertices) {
        const Projected p = project(v, panel.view);
        b = {std::min(b[0], p.u), std::max(b[1], p.u), std::min(b[2], p.v), std::max(b[3], p.v)};
      }
    extent = std::max({extent, b[1] - b[0], b[3] - b[2]});
    boxes.push_back(b);
  }
  const double scale = extent > 0 ? panel_pixels / extent : 1;

  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const DrawingPanel& panel = panels[k];
    const auto& b = boxes[k];
    const double x0 = margin + k * (panel_pixels + margin), y0 = margin + title_h;
    // Centre the view in its square; v grows upwards on screen.
    const double cu = 0.5 * (b[0] + b[1]), cv = 0.5 * (b[2] + b[3]);
    auto screen = [&](const Projected& p) {
      return std::pair{x0 + 0.5 * panel_pixels + (p.u - cu) * scale, y0 + 0.5 * panel_pixels - (p.v - cv) * scale};
    };
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_font_size(cr, 16);
    cairo_move_to(cr, x0, margin + 12);
    cairo_show_text(cr, panel.title.c_str());

    struct Tri {
      double depth;
      std::pair<double, double> p[3];
      double rgb[3];
    };
    std::vector<Tri> tris;
    const Vec3 eye = towards_viewer(panel.view);
    const Vec3 light = (1.0 / std::sqrt(3.0)) * (eye + Vec3{0.5, 0.8, 0.3});
    for (const DrawnMesh& d : meshes) {
      if (d.outline) continue;
      for (const auto& f : d.mesh->faces) {
        const Vec3 n = face_normal(*d.mesh, f);
        if (dot(n, eye) <= 0) continue;  // back faces are hidden by the front ones
        Tri t;
        t.depth = 0;
        for (int c = 0; c < 3; ++c) {
          const Projected p = project(d.mesh->vertices[f[c]], panel.view);
          t.depth += p.depth;
          t.p[c] = screen(p);
        }
        const double shade = 0.35 + 0.65 * std::fabs(dot(n, (1.0 / norm(light)) * light));
        for (int c = 0; c < 3; ++c) t.rgb[c] = std::min(1.0, d.rgb[c] * shade);
        tris.push_back(t);
      }
    }
    std::sort(tris.begin(), tris.end(), [](const Tri& a, const Tri& b) { return a.depth < b.depth; });
    for (const Tri& t : tris) {
      cairo_move_to(cr, t.p[0].first, t.p[0].second);
      cairo_line_to(cr, t.p[1].first, t.p[1].second);
      cairo_line_to(cr, t.p[2].first, t.p[2].second);
      cairo_close_path(cr);
      cairo_set_source_rgb(cr, t.rgb[0], t.rgb[1], t.rgb[2]);
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, 0.5);
      cairo_stroke(cr);
    }
    for (const DrawnMesh& d : meshes) {
      if (!d.outline) continue;
      cairo_set_source_rgb(cr, d.rgb[0], d.rgb[1], d.rgb[2]);
      cairo_set_line_width(cr, 1.5);
      for (const auto& [a, c] : feature_edges(*d.mesh)) {
        const auto pa = screen(project(d.mesh->vertices[a], panel.view));
        const auto pc = screen(project(d.mesh->vertices[c], panel.view));
        cairo_move_to(cr, pa.first, pa.second);
        cairo_line_to(cr, pc.first, pc.second);
        cairo_stroke(cr);
      }
    }
  }
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_set_font_size(cr, 13);
  cairo_move_to(cr, margin, height - 12);
  cairo_show_text(cr, caption.c_str());
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(path + ": cannot write the PNG: " + cairo_status_to_string(status));
}

}  // namespace blendem

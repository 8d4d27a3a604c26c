#include "blendem/render/bed_pictures.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace blendem {
namespace {

struct Panel {
  const char* title;
  int axis_label;  // which label colours the beads
  // Screen (u right, v up) and depth (towards the viewer) of a point.
  double (*u)(Vec3), (*v)(Vec3), (*depth)(Vec3);
  double u0, u1, v0, v1;  // m, the panel's extent
  bool slice;             // only beads within the slab about `cut`
  double (*cut_coord)(Vec3);
  double cut;
};

struct Colour {
  double r, g, b;
  const char* name;
};
constexpr Colour kGroupColours[] = {{0, 0, 0, "black"},           {1, 1, 1, "white"},
                                    {0.90, 0.62, 0, "orange"},     {0.34, 0.71, 0.91, "sky blue"},
                                    {0, 0.62, 0.45, "green"},      {0.94, 0.89, 0.26, "yellow"},
                                    {0, 0.45, 0.70, "blue"},       {0.84, 0.37, 0, "vermillion"}};
constexpr std::size_t kColours = sizeof kGroupColours / sizeof kGroupColours[0];

double px(Vec3 r) { return r.x; }
double py(Vec3 r) { return r.y; }
double pz(Vec3 r) { return r.z; }
double neg_x(Vec3 r) { return -r.x; }

}  // namespace

const char* group_colour_name(std::size_t group) { return kGroupColours[group % kColours].name; }

void draw_bed_picture(const std::string& path, const BedPictureInput& in, int panel_h) {
  const Vec3 lo = in.lo, hi = in.hi;
  double mean_r = 0;
  for (double r : in.radius) mean_r += r;
  mean_r = in.radius.empty() ? 1e-3 : mean_r / in.radius.size();
  const double slab = in.slab > 0 ? in.slab : 4 * mean_r;
  const double xc = 0.5 * (lo.x + hi.x), zc = 0.5 * (lo.z + hi.z);
  const bool by_group = !in.group_names.empty();
  const std::vector<Panel> panels =
      by_group ? std::vector<Panel>{{"front slice", 0, px, py, pz, lo.x, hi.x, lo.y, hi.y, true, pz, zc},
                                    {"side slice", 0, pz, py, neg_x, lo.z, hi.z, lo.y, hi.y, true, px, xc},
                                    {"top view", 0, pz, px, py, lo.z, hi.z, lo.x, hi.x, false, px, 0}}
               : std::vector<Panel>{{"front slice, x labels", 0, px, py, pz, lo.x, hi.x, lo.y, hi.y, true, pz, zc},
                                    {"front slice, y labels", 1, px, py, pz, lo.x, hi.x, lo.y, hi.y, true, pz, zc},
                                    {"side slice, z labels", 2, pz, py, neg_x, lo.z, hi.z, lo.y, hi.y, true, px, xc},
                                    {"top view, z labels", 2, pz, px, py, lo.z, hi.z, lo.x, hi.x, false, px, 0}};
  const double scale = panel_h / (hi.y - lo.y);  // pixels per metre, common to every panel
  const int margin = 24, title_h = 22, caption_h = 26;
  int width = margin;
  for (const Panel& p : panels) width += static_cast<int>(std::ceil((p.u1 - p.u0) * scale)) + margin;
  const int top_h = static_cast<int>(std::ceil((hi.x - lo.x) * scale));
  const int height = margin + title_h + std::max(panel_h, top_h) + caption_h + margin;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);

  std::vector<std::size_t> order;
  double x_left = margin;
  for (const Panel& p : panels) {
    const double w = (p.u1 - p.u0) * scale, h = (p.v1 - p.v0) * scale;
    const double top = margin + title_h;
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x_left, margin + 14);
    cairo_show_text(cr, p.title);
    // A mid grey ground, so that both black and white beads show.
    cairo_rectangle(cr, x_left, top, w, h);
    cairo_set_source_rgb(cr, 0.62, 0.66, 0.72);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    cairo_save(cr);
    cairo_rectangle(cr, x_left, top, w, h);
    cairo_clip(cr);
    order.clear();
    for (std::size_t i = 0; i < in.position.size(); ++i)
      if (!p.slice || std::fabs(p.cut_coord(in.position[i]) - p.cut) <= 0.5 * slab) order.push_back(i);
    // Painter's algorithm: the farthest first.
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return p.depth(in.position[a]) < p.depth(in.position[b]); });
    for (std::size_t i : order) {
      const Vec3 r = in.position[i];
      const double cx = x_left + (p.u(r) - p.u0) * scale, cy = top + h - (p.v(r) - p.v0) * scale;
      cairo_arc(cr, cx, cy, std::max(0.6, in.radius[i] * scale), 0, 2 * M_PI);
      if (by_group) {
        const Colour& c = kGroupColours[(i < in.group.size() ? in.group[i] : 0) % kColours];
        cairo_set_source_rgb(cr, c.r, c.g, c.b);
      } else {
        const bool b = i < in.labels.size() && ((in.labels[i] >> p.axis_label) & 1);
        cairo_set_source_rgb(cr, b ? 1 : 0, b ? 1 : 0, b ? 1 : 0);
      }
      cairo_fill(cr);
    }
    cairo_restore(cr);
    x_left += w + margin;
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, margin, height - margin + 4);
  cairo_show_text(cr, in.caption.c_str());
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(path + ": cannot write the picture (" + cairo_status_to_string(status) + ")");
}

}  // namespace blendem

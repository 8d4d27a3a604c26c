#include "blendem/io/case_walls.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "blendem/core/user_text.hpp"
#include "blendem/geometry/ribbon_mixer.hpp"
#include "blendem/geometry/stl_reader.hpp"
#include "blendem/io/sdf_file.hpp"
#include "blendem/walls/sdf_defaults.hpp"
#include "blendem/walls/shape_builders.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

constexpr Range kRestitution{0, 1, true, false};

unsigned add_grid_body(Model& model, const std::string& name, const TriangleMesh& mesh) {
  Shape s;
  s.kind = ShapeKind::grid;
  return add_body(model, name, {s}, mesh.bounds_min(), mesh.bounds_max());
}

void read_grid_settings(CaseTable& t, const WallContext& ctx, PendingMesh& p) {
  const double spacing_radius = ctx.smallest_radius > 0 ? ctx.smallest_radius : ctx.radius;
  p.spacing = t.quantity("sdf_spacing", dim::length, default_sdf_spacing(spacing_radius), positive());
  p.band = t.quantity("sdf_band", dim::length, ctx.radius + 2 * p.spacing, positive());
  if (p.band < ctx.radius + p.spacing)
    t.fail("sdf_band", "must reach at least one grid cell beyond the bead radius, or contacts are missed");
}

bool contains(Vec3 lo, Vec3 hi, Vec3 a, Vec3 b, double tol) {
  return a.x >= lo.x - tol && a.y >= lo.y - tol && a.z >= lo.z - tol && b.x <= hi.x + tol && b.y <= hi.y + tol &&
         b.z <= hi.z + tol;
}

}  // namespace

bool read_wall_material(CaseTable& t, const WallContext& ctx, Body& body) {
  if (t.has("material")) {
    const std::string name = t.text("material", "");
    if (ctx.wall_materials.empty())
      t.fail("material", "a wall names a material of the case's [[material]] list; this case has one [material]");
    std::string known;
    for (std::size_t k = 0; k < ctx.wall_materials.size(); ++k) {
      if (ctx.wall_materials[k] == name) body.material = static_cast<int>(k);
      known += (known.empty() ? "" : ", ") + in_quotes(ctx.wall_materials[k]);
    }
    if (body.material < 0) t.fail("material", "unknown material " + in_quotes(name) + "; the case's materials are " + known);
  }
  return body.material >= 0 || ctx.per_material_walls;
}

void read_rotation(CaseTable& r, RotationMotion& m) {
  m.enabled = true;
  m.axis_point = r.vector("axis_point", dim::length, {});
  const Vec3 axis = r.vector("axis", dim::none, {0, 0, 1});
  if (!(norm(axis) > 0)) r.fail("axis", "must be a non-zero vector");
  m.axis = (1.0 / norm(axis)) * axis;
  m.speed = r.quantity("speed", dim::angular_velocity, 0);
  m.ramp_time = r.quantity("ramp", dim::time, 0, non_negative());
  m.start_time = r.quantity("start", dim::time, 0, non_negative());
  r.finish();
}

void read_mesh_body(CaseTable& t, const WallContext& ctx, Model& model, std::vector<PendingMesh>& pending,
                    std::vector<std::string>& files) {
  const std::string name = t.text("name", "body" + std::to_string(model.bodies.size()));
  const std::string file = t.text("mesh", "");
  if (file.empty()) t.fail("mesh", "must name an STL file");
  fs::path path = ctx.mesh_dir.empty() ? fs::path(file) : fs::path(ctx.mesh_dir) / fs::path(file).filename();
  if (path.is_relative() && ctx.mesh_dir.empty()) path = fs::path(ctx.case_dir) / path;
  const std::string unit = t.text("unit", "mm");
  std::string error;
  const auto scale = parse_quantity("1 " + unit, error);
  if (!scale || scale->dimension != dim::length) t.fail("unit", "not a length unit: " + in_quotes(unit));
  if (t.has("shape")) t.fail("shape", "a mesh body has no [[body.shape]]; give either mesh or shapes");
  PendingMesh p;
  p.mesh = load_wall_mesh(path.string(), scale->value_si, unit);
  p.side = t.choice("side", "auto", {"auto", "inside", "outside"});
  p.table = t.path();
  p.file = path.string();
  read_grid_settings(t, ctx, p);
  p.body = add_grid_body(model, name, p.mesh);
  p.shape = model.bodies[p.body].first_shape;
  Body& body = model.bodies[p.body];
  if (t.has("container")) {
    p.container_given = true;
    body.is_container = t.boolean("container", false);
  }
  const bool from_materials = read_wall_material(t, ctx, body);
  body.restitution = t.number("restitution", from_materials ? NAN : body.restitution, kRestitution);
  body.friction = t.number("friction", from_materials ? NAN : body.friction, non_negative());
  if (auto r = t.subtable("rotation")) read_rotation(*r, body.motion);
  files.push_back(fs::absolute(path).string());
  pending.push_back(std::move(p));
  t.finish();
}

RibbonMixerSpec read_mixer(CaseTable& t, const WallContext& ctx, Model& model, std::vector<PendingMesh>& pending,
                           std::vector<TriangleMesh>& looks) {
  t.choice("type", "ribbon_mixer", {"ribbon_mixer"});
  RibbonMixerSpec spec;
  spec.box_casing = t.choice("casing", "trough", {"trough", "box"}) == "box";
  for (const MixerParameter& p : ribbon_mixer_parameters())
    spec.*p.value = t.quantity(p.key, p.dimension, spec.*p.value, positive());
  RibbonMixer mixer;
  try {
    mixer = build_ribbon_mixer(spec);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    t.fail(what.substr(0, what.find(':')), what.substr(what.find(':') + 2));
  }
  PendingMesh casing;
  read_grid_settings(t, ctx, casing);
  casing.side = "inside";
  casing.table = t.path();
  casing.body = add_grid_body(model, "casing", mixer.casing);
  casing.shape = model.bodies[casing.body].first_shape;
  // The blade as its parts (RibbonMixer): the shaft and the rods analytic, a
  // ribbons grid for each half of the shaft; the rods and grids bounded, so
  // that the wall kernel skips the parts a bead is far from. The cheap ones
  // first: a body's φ (least_distance) then skips the grids whose boxes are
  // no nearer than the least so far.
  std::vector<Shape> parts;
  parts.push_back(cylinder_exterior(mixer.axis_point, {0, 0, 1}, mixer.shaft_radius));
  for (const BladeRod& r : mixer.rods) parts.push_back(rod(r.a, r.b, r.radius));
  const unsigned first_grid = static_cast<unsigned>(parts.size());
  for (const TriangleMesh& half : mixer.ribbon_halves) {
    Shape g;
    g.kind = ShapeKind::grid;
    g.bounded = true;
    g.lo = half.bounds_min();
    g.hi = half.bounds_max();
    parts.push_back(g);
  }
  const unsigned blade_body = add_body(model, "blade", parts, mixer.blade.bounds_min(), mixer.blade.bounds_max());
  looks.resize(model.bodies.size());
  looks[blade_body] = mixer.blade;
  std::vector<PendingMesh> halves(mixer.ribbon_halves.size());
  for (std::size_t k = 0; k < halves.size(); ++k) {
    PendingMesh& h = halves[k];
    h.body = blade_body;
    h.shape = model.bodies[blade_body].first_shape + first_grid + static_cast<unsigned>(k);
    h.part = k == 0 ? "ribbons of the lower half" : "ribbons of the upper half";
    h.spacing = casing.spacing;
    h.band = casing.band;
    h.side = "outside";
    h.table = t.path();
    h.mesh = std::move(mixer.ribbon_halves[k]);
  }
  model.bodies[casing.body].is_container = true;
  casing.container_given = true;
  // Both bodies take the material's wall law unless the mixer gives its own.
  const Material& material = model.materials.materials.front();
  Body& casing_body = model.bodies[casing.body];
  const bool from_materials = read_wall_material(t, ctx, casing_body);
  const double e = t.number("wall_restitution", from_materials ? NAN : material.wall_restitution, kRestitution);
  const double mu = t.number("wall_friction", from_materials ? NAN : material.wall_friction, non_negative());
  for (unsigned b : {casing.body, blade_body}) {
    model.bodies[b].material = casing_body.material;
    model.bodies[b].restitution = e;
    model.bodies[b].friction = mu;
  }
  RotationMotion& m = model.bodies[blade_body].motion;
  m.enabled = true;
  m.axis_point = mixer.axis_point;
  m.axis = {0, 0, 1};
  m.speed = t.quantity("speed", dim::angular_velocity, 0);
  m.ramp_time = t.quantity("ramp", dim::time, 0, non_negative());
  m.start_time = t.quantity("start", dim::time, 0, non_negative());
  casing.mesh = std::move(mixer.casing);
  pending.push_back(std::move(casing));
  for (PendingMesh& h : halves) pending.push_back(std::move(h));
  t.finish();
  return spec;
}

void bake_pending_meshes(std::vector<PendingMesh>& pending, const WallContext& ctx, Model& model, bool bake) {
  for (PendingMesh& p : pending) {
    Body& body = model.bodies[p.body];
    if (p.side == "auto") {
      // A casing: its box holds every other body's.
      bool holds_all = true;
      for (unsigned b = 0; b < model.bodies.size(); ++b)
        if (b != p.body)
          holds_all = holds_all && contains(body.bounds_min, body.bounds_max, model.bodies[b].bounds_min,
                                            model.bodies[b].bounds_max, 1e-6);
      p.side = holds_all ? "inside" : "outside";
      spdlog::info("{}: mesh of body '{}' taken as a {} (side = \"{}\")", p.table, body.name,
                   p.side == "inside" ? "container" : "solid", p.side);
    }
    if (!p.container_given) body.is_container = p.side == "inside";
    if (!bake) continue;
    const SdfBakeSettings settings{p.spacing, p.band, p.side == "inside" ? FreeSide::inside : FreeSide::outside};
    CachedSdf grid;
    try {
      grid = load_or_bake_sdf(p.mesh, settings, ctx.cache_dir);
    } catch (const std::invalid_argument& e) {
      throw InputError(p.table + ": body '" + body.name + "'" + (p.part.empty() ? "" : " (" + p.part + ")") + ": " +
                       e.what());
    }
    model.shapes[p.shape].grid = model.add_grid(grid.grid);
    spdlog::info("body '{}'{}: SDF grid {} ({} bricks, {:.1f} MB, spacing {:.4g} mm)", body.name,
                 p.part.empty() ? std::string() : " (" + p.part + ")",
                 grid.from_cache ? "read from the cache" : "baked", grid.grid->stored_bricks(),
                 grid.grid->bytes() / 1e6, p.spacing * 1e3);
  }
  warn_of_meshes_far_away(pending, model);
}

double box_gap(const Body& a, const Body& b) {
  const auto gap = [](double lo_a, double hi_a, double lo_b, double hi_b) {
    return std::max({0.0, lo_b - hi_a, lo_a - hi_b});
  };
  const Vec3 d{gap(a.bounds_min.x, a.bounds_max.x, b.bounds_min.x, b.bounds_max.x),
               gap(a.bounds_min.y, a.bounds_max.y, b.bounds_min.y, b.bounds_max.y),
               gap(a.bounds_min.z, a.bounds_max.z, b.bounds_min.z, b.bounds_max.z)};
  return norm(d);
}

void warn_of_meshes_far_away(const std::vector<PendingMesh>& pending, const Model& model) {
  bool containers = false;
  for (const Body& c : model.bodies) containers = containers || c.is_container;
  for (const PendingMesh& p : pending) {
    const Body& body = model.bodies[p.body];
    if (body.is_container) continue;
    // Measured from the containers, or where there is none (a casing that
    // does not hold this body is not taken as one) from every other body.
    double nearest = std::numeric_limits<double>::infinity();
    for (unsigned b = 0; b < model.bodies.size(); ++b)
      if (b != p.body && (model.bodies[b].is_container || !containers))
        nearest = std::min(nearest, box_gap(model.bodies[b], body));
    if (!std::isfinite(nearest) || nearest <= 0) continue;
    spdlog::warn("{}: the mesh {} (body '{}') lies {:.3g} m {}: no bead can touch it and the domain grows to hold "
                 "it (a slower run){}; are its unit and position right?",
                 p.table, p.file, body.name, nearest,
                 containers ? "outside every container" : "away from every other body",
                 containers ? "" : ", and no casing is taken as the container around it");
  }
}

}  // namespace blendem

#include "blendem/io/case_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "blendem/contact/damping.hpp"
#include "blendem/fill/lattice.hpp"
#include "blendem/fill/placement.hpp"
#include "blendem/core/user_text.hpp"
#include "blendem/geometry/mesh_shapes.hpp"
#include "blendem/io/cache_dir.hpp"
#include "blendem/io/case_table.hpp"
#include "blendem/io/case_groups.hpp"
#include "blendem/io/case_materials.hpp"
#include "blendem/io/case_sizes.hpp"
#include "blendem/io/case_walls.hpp"
#include "blendem/particles/coarse_grain.hpp"
#include "blendem/walls/shape_builders.hpp"

namespace blendem {
namespace {

constexpr Range kRestitution{0, 1, true, false};  // e in (0, 1]
constexpr double kInf = 1e300;

struct Bounds {
  Vec3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  bool finite = false;
  void add(Vec3 a, Vec3 b) {
    lo = {std::min(lo.x, a.x), std::min(lo.y, a.y), std::min(lo.z, a.z)};
    hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
    finite = true;
  }
};

Vec3 unit_vector(CaseTable& t, const std::string& key, Vec3 fallback) {
  const Vec3 v = t.vector(key, dim::none, fallback);
  if (!(norm(v) > 0)) t.fail(key, "must be a non-zero vector");
  return (1.0 / norm(v)) * v;
}

void read_shape(CaseTable& t, std::vector<Shape>& shapes, Bounds& bounds, TriangleMesh& looks) {
  const std::string type =
      t.choice("type", "", {"box_interior", "half_space", "cylinder_interior", "cylinder_exterior", "capsule", "rod"});
  if (type == "box_interior") {
    const Vec3 lo = t.vector("min", dim::length, {});
    const Vec3 hi = t.vector("max", dim::length, {});
    if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z)) t.fail("max", "must exceed min in x, y and z");
    for (const Shape& s : box_interior(lo, hi)) shapes.push_back(s);
    bounds.add(lo, hi);
    append_mesh(looks, box_mesh(lo, hi));
  } else if (type == "half_space") {
    shapes.push_back(half_space(t.vector("point", dim::length, {}), unit_vector(t, "normal", {0, 1, 0})));
  } else if (type == "rod") {
    const Vec3 a = t.vector("a", dim::length, {}), b = t.vector("b", dim::length, {});
    const double r = t.quantity("radius", dim::length, 0, positive());
    if (!(norm(b - a) > 0)) t.fail("b", "must differ from a (a rod has a length)");
    if (!std::isfinite(norm(b - a)) || !std::isfinite(r)) t.fail("b", "is too far from a (the rod's length overflows)");
    const Shape s = rod(a, b, r);
    shapes.push_back(s);
    append_mesh(looks, cylinder_mesh(a, b, r, 24));
    bounds.add(s.lo, s.hi);
  } else if (type == "capsule") {
    const Vec3 a = t.vector("a", dim::length, {}), b = t.vector("b", dim::length, {});
    const double r = t.quantity("radius", dim::length, 0, positive());
    shapes.push_back(capsule(a, b, r));
    append_mesh(looks, cylinder_mesh(a, b, r, 24));
    append_mesh(looks, sphere_mesh(a, r, 2));
    append_mesh(looks, sphere_mesh(b, r, 2));
    bounds.add({std::min(a.x, b.x) - r, std::min(a.y, b.y) - r, std::min(a.z, b.z) - r},
               {std::max(a.x, b.x) + r, std::max(a.y, b.y) + r, std::max(a.z, b.z) + r});
  } else {
    const Vec3 p = t.vector("point", dim::length, {});
    const Vec3 axis = unit_vector(t, "axis", {0, 0, 1});
    const double r = t.quantity("radius", dim::length, 0, positive());
    shapes.push_back(type == "cylinder_interior" ? cylinder_interior(p, axis, r) : cylinder_exterior(p, axis, r));
  }
  t.finish();
}

void read_body(CaseTable& t, Model& model, const Material& material, Bounds& domain, const WallContext& ctx,
               std::vector<PendingMesh>& pending, std::vector<std::string>& files, std::vector<TriangleMesh>& looks) {
  if (t.has("mesh")) {
    const std::size_t before = model.bodies.size();
    read_mesh_body(t, ctx, model, pending, files);
    for (std::size_t b = before; b < model.bodies.size(); ++b)
      domain.add(model.bodies[b].bounds_min, model.bodies[b].bounds_max);
    return;
  }
  std::vector<Shape> shapes;
  Bounds bounds;
  const std::string name = t.text("name", "body" + std::to_string(model.bodies.size()));
  TriangleMesh look;
  for (CaseTable& s : t.array_of_tables("shape")) read_shape(s, shapes, bounds, look);
  if (shapes.empty()) t.fail("", "a body needs at least one [[body.shape]]");
  if (auto lo = t.optional_vector("bounds_min", dim::length)) {
    const Vec3 hi = t.vector("bounds_max", dim::length, {});
    bounds = Bounds{};
    bounds.add(*lo, hi);
  } else if (t.has("bounds_max")) {
    t.fail("bounds_max", "give bounds_min too");
  }
  if (!bounds.finite)
    t.fail("", "body '" + name + "' has only unbounded shapes; give bounds_min and bounds_max (m) for the domain");
  const unsigned b = add_body(model, name, shapes, bounds.lo, bounds.hi);
  looks.resize(model.bodies.size());
  looks[b] = std::move(look);
  Body& body = model.bodies[b];
  const bool from_materials = read_wall_material(t, ctx, body);
  body.restitution = t.number("restitution", from_materials ? NAN : material.wall_restitution, kRestitution);
  body.friction = t.number("friction", from_materials ? NAN : material.wall_friction, non_negative());
  body.is_container = t.boolean("container", false);
  if (auto r = t.subtable("rotation")) read_rotation(*r, body.motion);
  domain.add(bounds.lo, bounds.hi);
  t.finish();
}

// A placement region of more lattice sites than can be searched is refused,
// on `t` (the table that holds region_min and region_max, or the root).
void check_lattice_sites(CaseTable& t, const ParticleSpec& p, const std::string& table) {
  const LatticeSpec lattice{p.region_min, p.region_max, p.spacing, p.jitter, 0, p.seed, p.fcc};
  if (const std::uint64_t sites = lattice_site_count(lattice); sites > kMaxLatticeSites)
    t.fail(t.has("region_min") ? "region_min" : "",
           "the placement region (" + std::string(t.has("region_min") ? "" : "by default the whole domain, ") +
               "with this spacing) holds " +
               (sites == std::numeric_limits<std::uint64_t>::max() ? std::string("more than 10^19")
                                                                   : std::to_string(sites)) +
               " lattice sites; at most " + std::to_string(kMaxLatticeSites) + " are searched: give " + table +
               ".region_min/max about the bed");
}

// [particles]: one material's beads (the single-material form).
void read_particles(CaseTable& root, Case& c, const Bounds& domain, double d_max, double l) {
  ParticleSpec& p = c.particles;
  auto pt = root.subtable("particles");
  if (!pt) root.fail("", "the case has no [particles] table");
  c.original_count = static_cast<std::size_t>(pt->integer("count", 1000, 1, 50'000'000));
  p.count = coarse_count(c.original_count, l);
  p.region_min = pt->vector("region_min", dim::length, domain.lo);
  p.region_max = pt->vector("region_max", dim::length, domain.hi);
  if (!(p.region_max.x > p.region_min.x && p.region_max.y > p.region_min.y && p.region_max.z > p.region_min.z))
    pt->fail("region_max", "must exceed region_min in x, y and z");
  p.fcc = pt->choice("lattice", "cubic", {"cubic", "fcc"}) == "fcc";
  const std::string largest = c.sized ? "the largest bead's diameter" : "the particle diameter";
  p.spacing = l * pt->quantity("spacing", dim::length, 1.1 * d_max / l, positive());
  if (p.spacing < d_max) pt->fail("spacing", "must be at least " + largest + ", or beads start overlapping");
  p.jitter = l * pt->quantity("jitter", dim::length, 0.05 * d_max / l, non_negative());
  if (2 * p.jitter > p.spacing - d_max)
    pt->fail("jitter", "must be below (spacing − " + std::string(c.sized ? "largest " : "") +
                           "diameter)/2, or beads may overlap");
  p.seed = static_cast<std::uint64_t>(pt->integer("seed", 1, 0, 1LL << 62));
  pt->accept("size");  // read above
  p.sized = c.sized, p.size = c.size;
  p.initial_velocity = pt->vector("initial_velocity", dim::velocity, {});
  check_lattice_sites(*pt, p, "particles");
  pt->finish();
}

}  // namespace

std::vector<std::string> case_warnings(const Case& c) {
  std::vector<std::string> out;
  for (const Clearance& g : c.mixer_clearances)
    if (g.gap < c.largest_diameter) {
      std::ostringstream line;
      line.precision(3);
      line << "[mixer]: the gap '" << g.what << "' is " << g.gap * 1e3 << " mm, narrower than the largest bead ("
           << c.largest_diameter * 1e3 << " mm): a bead the blade sweeps into it is pinched (docs/GUARDS.md)";
      out.push_back(line.str());
    }
  const ParticleSpec& p = c.particles;
  const double gap = p.spacing - c.largest_diameter;
  if (p.groups.empty() && p.fcc && 2 * std::sqrt(2.0) * p.jitter > gap) {
    std::ostringstream line;
    line.precision(3);
    line << "[particles]: on the fcc lattice a jitter of " << p.jitter * 1e3 << " mm lets nearest beads overlap by up to "
         << 100 * (2 * std::sqrt(2.0) * p.jitter - gap) / c.largest_diameter
         << "% of d at placement (below (spacing − d)/(2√2) = " << gap / (2 * std::sqrt(2.0)) * 1e3
         << " mm they cannot)";
    out.push_back(line.str());
  }
  return out;
}

Case load_case(const std::string& file, const CaseLoadOptions& options) {
  return load_case_text(read_case_bytes(file), file, options);
}

Case load_case_text(const std::string& text, const std::string& file, const CaseLoadOptions& options) {
  const toml::table root_table = parse_case_text(text, file);
  CaseTable root(root_table, "", file);
  Case c;
  c.file = file;
  c.name = root.text("name", std::filesystem::path(file).stem().string());
  c.name_given = root.has("name");
  if (const std::string problem = run_name_problem(c.name); !problem.empty())
    root.fail(root.has("name") ? "name" : "",
              (root.has("name") ? "" : "the run's name, from the file's name, ") + problem +
                  (root.has("name") ? "" : "; give name = \"...\""));
  Model& model = c.model;

  Material material;
  // [[material]] / [[particles]]: groups of beads, type k for group k.
  const bool grouped = has_bead_groups(root);
  BeadGroups groups;
  if (grouped) {
    groups = read_bead_groups(root, model.materials);
    material = model.materials.materials.front();
    material.diameter = groups.volume_mean;
  } else if (auto t = root.subtable("material")) {
    material = read_material(*t, model.materials);
  }
  // [particles.size], before the walls: their grids follow the largest and
  // the smallest bead. The material's diameter becomes the distribution's
  // volume-mean diameter (the analysis cells follow it).
  if (auto pt = grouped ? std::nullopt : root.subtable("particles"))
    if (auto st = pt->subtable("size")) {
      c.size = read_size_distribution(*st);
      c.sized = true;
      if (auto mt = root.subtable("material"); mt && mt->has("diameter"))
        mt->fail("diameter", "the beads' sizes are given in [particles.size]; give only one of the two");
      material.diameter = expected_volume_mean_diameter(c.size);
    }
  // Everything in the case describes the original beads; the model gets the
  // coarse ones. Lengths that describe the beads' arrangement (lattice
  // spacing, jitter, neighbor skin) scale with them.
  const double l = root.number("coarse_grain", 1, {1, 20, false, false});
  c.coarse_grain = l;
  if (l != 1 && (c.sized || grouped))
    root.fail("coarse_grain", "the coarse-grain model takes beads of one size and material; with " +
                                  std::string(grouped ? "[[particles]] groups" : "[particles.size]") +
                                  " give coarse_grain = 1");
  if (l != 1 && model.materials.contact_model != ContactModel::linear)
    root.fail("coarse_grain", "the coarse-grain model is the linear law's (docs/COARSE_GRAIN.md); with "
                              "contact_law = \"hertz_mindlin\" give coarse_grain = 1");
  c.original_material = material;
  material = coarse_material(material, l);
  if (!grouped) model.materials.materials = {material};
  const double d = material.diameter;
  c.bead_diameter = d;
  // The extremes of the beads' sizes (both d without a distribution).
  const double d_min = grouped ? groups.smallest : c.sized ? c.size.smallest() : d;
  const double d_max = grouped ? groups.largest : c.sized ? c.size.largest() : d;
  c.largest_diameter = d_max;

  auto sim = root.subtable("simulation");
  double dt = 1e-5;
  bool allow_large_dt = false;
  if (sim) {
    dt = sim->quantity("time_step", dim::time, dt, positive());
    allow_large_dt = sim->boolean("allow_large_time_step", false);
    c.duration = sim->quantity("duration", dim::time, c.duration, positive());
    model.gravity = sim->vector("gravity", dim::acceleration, model.gravity);
  }
  model.time_step = dt;
  const bool hertz = model.materials.contact_model == ContactModel::hertz_mindlin;
  // Each material's smallest bead: Eq. 15 for the linear spring, a fifth of
  // the Rayleigh time for Hertz's.
  c.critical_time_step = INFINITY;
  for (std::size_t k = 0; k < model.materials.count(); ++k) {
    Material smallest = model.materials.materials[k];
    smallest.diameter = grouped ? groups.groups[k].smallest(smallest.diameter) : d_min;
    c.critical_time_step = std::min(
        c.critical_time_step, hertz ? kRayleighFraction * rayleigh_time(0.5 * smallest.diameter, smallest.density,
                                                                          smallest.youngs_modulus,
                                                                          smallest.poisson_ratio)
                                    : critical_time_step(smallest.mass(), smallest.stiffness));
  }
  if (dt > c.critical_time_step && !allow_large_dt) {
    std::ostringstream out;
    out.precision(3);
    out << "time step " << dt << " s exceeds the criterion "
        << (hertz ? "0.2·T_R (the Rayleigh time of the beads) = " : "(π/5)·√(m/k) = ") << c.critical_time_step
        << (hertz ? " s" : " s (Eq. 15)") << "; set simulation.allow_large_time_step = true to run it anyway";
    if (sim) sim->fail("time_step", out.str());
    root.fail("simulation", out.str() + " (the default time step is 1e-5 s)");
  }
  if (c.duration / dt > 1e12) sim->fail("duration", "needs more than 10¹² steps");
  if (sim) sim->finish();

  model.neighbor.skin = 0.1 * d;
  if (auto t = root.subtable("neighbor")) {
    model.neighbor.skin = l * t->quantity("skin", dim::length, model.neighbor.skin / l, positive());
    model.neighbor.resort_every = static_cast<unsigned>(t->integer("resort_every", 20, 0, 1000000));
    model.neighbor.wall_cull = t->boolean("wall_cull", true);
    t->finish();
  }
  if (auto t = root.subtable("guards")) {
    GuardSettings& g = model.guards;
    g.max_overlap_fraction = t->number("max_overlap", g.max_overlap_fraction, {0, 1, true, false});
    g.hard_overlap_fraction =
        t->number("hard_overlap", std::max(g.hard_overlap_fraction, g.max_overlap_fraction), {0, 1, true, false});
    if (g.hard_overlap_fraction < g.max_overlap_fraction) {
      std::ostringstream why;
      why << "is below max_overlap = " << g.max_overlap_fraction
          << " (a run stops at once beyond hard_overlap, and after overlap_hold beyond max_overlap)";
      t->fail("hard_overlap", why.str());
    }
    // "none" (the default): a held overlap is reported and never stops the run alone.
    if (t->holds_word("overlap_hold", "none"))
      t->accept("overlap_hold");
    else
      g.overlap_hold = t->quantity("overlap_hold", dim::time, g.overlap_hold, non_negative());
    g.report_overlap_fraction = t->number("report_overlap", 0.5 * g.max_overlap_fraction, {0, 1, true, false});
    g.max_speed = t->quantity("max_speed", dim::velocity, g.max_speed, positive());
    t->finish();
  }
  if (auto t = root.subtable("output")) {
    c.output.series_interval = t->quantity("series_interval", dim::time, c.output.series_interval, positive());
    c.output.snapshot_interval = t->quantity("snapshot_interval", dim::time, 0, non_negative());
    c.output.log_interval = t->quantity("log_interval", dim::time, c.output.log_interval, positive());
    c.output.checkpoint_interval =
        t->quantity("checkpoint_interval", dim::time, c.output.checkpoint_interval, positive());
    c.output.vtk = t->boolean("vtk", c.output.vtk);
    t->finish();
  }

  Bounds domain;
  WallContext walls;
  walls.case_dir = std::filesystem::path(file).parent_path().string();
  walls.mesh_dir = options.mesh_dir;
  walls.cache_dir = options.cache_dir == "-" ? default_cache_dir() : options.cache_dir;
  walls.radius = 0.5 * d_max;
  walls.smallest_radius = 0.5 * d_min;
  for (const Material& m : model.materials.wall_materials) walls.wall_materials.push_back(m.name);
  walls.per_material_walls = grouped;
  std::vector<PendingMesh> pending;
  if (auto t = root.subtable("mixer")) {
    c.mixer_clearances = ribbon_mixer_clearances(read_mixer(*t, walls, model, pending, c.body_meshes));
    for (const Body& b : model.bodies) domain.add(b.bounds_min, b.bounds_max);
  }
  for (CaseTable& b : root.array_of_tables("body"))
    read_body(b, model, material, domain, walls, pending, c.mesh_files, c.body_meshes);
  if (model.bodies.empty()) root.fail("", "the case has no [[body]] and no [mixer]: particles would fall forever");

  ParticleSpec& p = c.particles;
  if (grouped) {
    p.groups = groups.groups;
    p.count = c.original_count = groups.count;
    read_placement(root, p, domain.lo, domain.hi, groups.largest_in_bed);
    if (auto t = root.subtable("placement"))
      check_lattice_sites(*t, p, "placement");
    else
      check_lattice_sites(root, p, "placement");
  } else {
    if (root.has("placement"))
      root.fail("placement", "[placement] is for [[particles]] groups; a [particles] table holds its own region, "
                             "lattice, spacing, jitter and seed");
    read_particles(root, c, domain, d_max, l);
  }
  domain.add(p.region_min, p.region_max);

  // The cells are the original beads' (the same physical sampling volume), the
  // top layer three original diameters deep, but never thinner than one coarse bead.
  c.analysis.reference_diameter = c.original_material.diameter;
  c.analysis.bead_diameter = d;
  for (const ParticleGroup& g : c.particles.groups) c.analysis.components.push_back(g.name);
  const double default_depth = std::max(3 * c.original_material.diameter, d);
  if (auto t = root.subtable("analysis")) {
    AnalysisSettings& a = c.analysis;
    a.interval = t->quantity("interval", dim::time, a.interval, non_negative());
    a.ratios = t->numbers("ratios", a.ratios, {1, 1e6, false, false});
    a.keep_fraction = t->number("keep_fraction", a.keep_fraction, {0, 1, false, false});
    a.packing = t->number("packing", a.packing, {0, 1, true, false});
    if (a.interval > 0 && a.interval < dt) t->fail("interval", "must be at least one time step (or 0: off)");
    const std::vector<double> cells = t->numbers("surface_cells", {27, 52}, {1, 10000, false, false});
    if (cells.size() != 2 || cells[0] != std::floor(cells[0]) || cells[1] != std::floor(cells[1]))
      t->fail("surface_cells", "must be two whole numbers: segments across (x) and along the shaft (z)");
    a.surface.cells_x = static_cast<int>(cells[0]);
    a.surface.cells_z = static_cast<int>(cells[1]);
    a.surface.depth = t->quantity("surface_depth", dim::length, default_depth, positive());
    t->finish();
  }
  if (c.analysis.surface.depth == 0) c.analysis.surface.depth = default_depth;
  if (auto t = root.subtable("fill")) {
    FillSettings& f = c.fill;
    f.settle = t->boolean("settle", true);
    f.rest_speed = t->quantity("rest_speed", dim::velocity, f.rest_speed, positive());
    f.max_time = t->quantity("max_time", dim::time, f.max_time, positive());
    f.check_interval = t->quantity("check_interval", dim::time, f.check_interval, positive());
    if (f.check_interval < dt) t->fail("check_interval", "must be at least one time step");
    if (t->has("bed")) {
      const std::string bed = t->text("bed", "");
      if (bed.empty()) t->fail("bed", "must name a snapshot file (.bin)");
      const std::filesystem::path path(bed);
      c.fill_bed = path.is_absolute() ? path.string() : (std::filesystem::path(file).parent_path() / path).string();
    }
    t->finish();
  }

  // Pad the domain so that beads at the walls are in interior cells.
  const Vec3 pad{2 * d_max, 2 * d_max, 2 * d_max};
  model.domain_min = domain.lo - pad;
  model.domain_max = domain.hi + pad;
  root.finish();
  // Last, once every key is known to be good: baking takes seconds.
  bake_pending_meshes(pending, walls, model, options.bake);
  c.body_meshes.resize(model.bodies.size());
  for (PendingMesh& p : pending)
    if (p.part.empty()) c.body_meshes[p.body] = std::move(p.mesh);  // a part's body has its whole look already
  model.build_contact_laws();
  return c;
}

}  // namespace blendem

// A meshed wall (baked SDF) against the same wall as an analytic shape: the
// same bead at the same place feels the same force; a bead dropped on a
// meshed plane bounces and comes to rest as on the analytic plane.
#include <gtest/gtest.h>

#include "blendem/core/constants.hpp"
#include "blendem/geometry/mesh_shapes.hpp"
#include "blendem/geometry/sdf_bake.hpp"
#include "blendem/integrate/leaks.hpp"
#include "blendem/walls/sdf_defaults.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

constexpr double kR = 0.75e-3;

unsigned add_mesh_body(Model& model, const TriangleMesh& mesh, FreeSide side) {
  const double h = default_sdf_spacing(kR);
  auto grid = std::make_shared<const SdfGrid>(bake_sdf(mesh, {h, default_sdf_band(kR, kR), side}));
  Shape s;
  s.kind = ShapeKind::grid;
  s.grid = model.add_grid(grid);
  const unsigned b = add_body(model, "mesh", {s}, mesh.bounds_min(), mesh.bounds_max());
  model.bodies[b].is_container = side == FreeSide::inside;
  model.build_contact_laws();
  return b;
}

// A slab whose top face is tilted against the grid axes, and its top plane.
const Mat3 kTilt = rotation_about({0.6, 0, 0.8}, 0.3);
const Vec3 kUp = kTilt * Vec3{0, 1, 0};

TriangleMesh tilted_slab() {
  TriangleMesh m = box_mesh({-0.02, -0.004, -0.02}, {0.02, 0, 0.02});
  for (Vec3& v : m.vertices) v = kTilt * v;
  return m;
}

// Contact forces on beads at given centres (one evaluation, nothing moves).
std::vector<Vec3> wall_forces(const Model& model, const std::vector<Vec3>& centres, Vec3 velocity = {}) {
  State state;
  add_particles(state.particles, model.materials, 0, centres);
  for (Vec3& v : state.particles.velocity) v = velocity;
  initialize(model, state);
  std::vector<Vec3> f(centres.size());
  for (std::size_t i = 0; i < centres.size(); ++i) f[state.particles.id[i]] = state.particles.force[i];
  return f;
}

void expect_same_forces(const std::vector<Vec3>& meshed, const std::vector<Vec3>& analytic) {
  ASSERT_EQ(meshed.size(), analytic.size());
  double worst = 0;
  for (std::size_t i = 0; i < meshed.size(); ++i) {
    const Vec3 a = analytic[i], m = meshed[i];
    ASSERT_GT(norm(a), 0);
    worst = std::max(worst, norm(m - a) / norm(a));
  }
  EXPECT_LT(worst, 0.01);
  std::printf("largest force difference %.4f%% over %zu beads\n", worst * 100, meshed.size());
}

TEST(MeshWall, TiltedPlaneGivesTheAnalyticForce) {
  const Material mat = test::table1_material();
  const Vec3 lo{-0.03, -0.03, -0.03}, hi{0.03, 0.03, 0.03};
  Model meshed = test::model_with(mat, lo, hi), analytic = test::model_with(mat, lo, hi);
  add_mesh_body(meshed, tilted_slab(), FreeSide::outside);
  add_body(analytic, "plane", {half_space({0, 0, 0}, kUp)}, lo, hi);
  analytic.build_contact_laws();
  // Beads over the face at overlaps of 1% to 20% of R, at scattered places in the cells.
  std::vector<Vec3> centres;
  const Vec3 t1 = kTilt * Vec3{1, 0, 0}, t2 = kTilt * Vec3{0, 0, 1};
  for (int k = 0; k < 40; ++k) {
    const double overlap = kR * (0.01 + 0.19 * k / 39);
    centres.push_back((kR - overlap) * kUp + (0.37e-3 * k - 7e-3) * t1 + (0.53e-3 * (k % 7) - 1.6e-3) * t2);
  }
  expect_same_forces(wall_forces(meshed, centres, {0.01, -0.02, 0.005}),
                     wall_forces(analytic, centres, {0.01, -0.02, 0.005}));
}

TEST(MeshWall, BeadDroppedOnAMeshedPlaneBouncesAndRestsAsOnTheAnalyticOne) {
  const Material mat = test::table1_material();
  const Vec3 lo{-0.03, -0.03, -0.03}, hi{0.03, 0.03, 0.03};
  struct Outcome {
    double rebound_speed = 0, rest_force = 0, rest_height = 0;
  };
  auto drop = [&](bool mesh) {
    Model model = test::model_with(mat, lo, hi);
    model.gravity = -9.81 * kUp;  // straight down onto the tilted plane
    if (mesh) {
      add_mesh_body(model, tilted_slab(), FreeSide::outside);
    } else {
      add_body(model, "plane", {half_space({0, 0, 0}, kUp)}, lo, hi);
      model.build_contact_laws();
    }
    State state;
    const std::vector<Vec3> start = {(kR + 0.2e-3) * kUp + 1.3e-3 * (kTilt * Vec3{1, 0, 0})};
    add_particles(state.particles, model.materials, 0, start);
    state.particles.velocity[0] = -0.1 * kUp;
    initialize(model, state);
    Outcome o;
    bool touched = false;
    while (state.time < 0.3) {
      step(model, state);
      const double vn = dot(state.particles.velocity[0], kUp);
      if (state.diagnostics.wall_contacts > 0) touched = true;
      if (touched && state.diagnostics.wall_contacts == 0 && o.rebound_speed == 0) o.rebound_speed = vn;
    }
    o.rest_force = dot(state.loads[0].force, -1.0 * kUp);
    o.rest_height = dot(state.particles.position[0], kUp);
    return o;
  };
  const Outcome m = drop(true), a = drop(false);
  ASSERT_GT(a.rebound_speed, 0.05);
  EXPECT_NEAR(m.rebound_speed / a.rebound_speed, 1.0, 0.01);
  EXPECT_NEAR(m.rest_force / a.rest_force, 1.0, 0.01);
  EXPECT_NEAR(a.rest_force, mat.mass() * 9.81, 0.01 * mat.mass() * 9.81);
  EXPECT_NEAR(m.rest_height, a.rest_height, 0.01 * kR);
}

TEST(MeshWall, RotatingMeshedDrumGivesTheAnalyticForces) {
  const Material mat = test::table1_material();
  const double radius = 0.04, length = 0.03;
  const Vec3 lo{-radius, -radius, 0}, hi{radius, radius, length};
  Model meshed = test::model_with(mat, lo, hi), analytic = test::model_with(mat, lo, hi);
  const unsigned md = add_mesh_body(meshed, cylinder_mesh({0, 0, 0}, {0, 0, length}, radius, 4096), FreeSide::inside);
  const unsigned ad = add_body(analytic, "drum",
                               {cylinder_interior({0, 0, 0}, {0, 0, 1}, radius), half_space({0, 0, 0}, {0, 0, 1}),
                                half_space({0, 0, length}, {0, 0, -1})},
                               lo, hi);
  for (auto [model, b] : {std::pair{&meshed, md}, std::pair{&analytic, ad}}) {
    RotationMotion& m = model->bodies[b].motion;
    m.enabled = true;
    m.axis = {0, 0, 1};
    m.speed = 30 * 2 * kPi / 60;
    m.start_time = -0.25;  // turning, and already turned by 45°, at t = 0
    model->build_contact_laws();
  }
  // Beads against the mantle all round, at overlaps of 10% to 20% of R.
  std::vector<Vec3> centres;
  for (int k = 0; k < 48; ++k) {
    const double angle = 2 * kPi * k / 48 + 0.013 * k, overlap = kR * (0.1 + 0.1 * (k % 5) / 4);
    const double rho = radius - kR + overlap;
    centres.push_back({rho * std::cos(angle), rho * std::sin(angle), 0.01 + 0.2e-3 * k});
  }
  const std::vector<Vec3> fm = wall_forces(meshed, centres), fa = wall_forces(analytic, centres);
  expect_same_forces(fm, fa);
  // The moving wall drags the beads along: a tangential force in the direction of rotation.
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Vec3 along = cross(Vec3{0, 0, 1}, (1.0 / norm(centres[i])) * centres[i]);
    EXPECT_GT(dot(fm[i], along), 0.5 * dot(fa[i], along));
    EXPECT_GT(dot(fa[i], along), 0);
  }
}

TEST(MeshWall, BeadsInsideTheMaterialOrOutsideTheCasingAreLeaks) {
  const Material mat = test::table1_material();
  const Vec3 lo{-0.03, -0.03, -0.03}, hi{0.03, 0.03, 0.03};
  Model model = test::model_with(mat, lo, hi);
  add_mesh_body(model, box_mesh({-0.02, -0.02, -0.02}, {0.02, 0.02, 0.02}), FreeSide::inside);   // casing
  add_mesh_body(model, sphere_mesh({0, 0, 0}, 0.005, 4), FreeSide::outside);                     // solid ball
  State state;
  // Free; inside the ball, deep and shallow; in the casing's wall band; far outside the casing.
  const std::vector<Vec3> at = {{0.01, 0.01, 0.01}, {0, 0, 0},    {0.0049, 0, 0},
                                {0.0201, 0, 0},     {0.1, 0, 0}, {-0.015, 0.012, 0}};
  add_particles(state.particles, model.materials, 0, at);
  initialize(model, state);
  EXPECT_EQ(count_leaks(model, state), 4u);
}

}  // namespace
}  // namespace blendem

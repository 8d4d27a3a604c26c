// Two shapes of one body that touch a bead with nearly the same normal are
// one surface (two rods fused side by side, a crease shallower than 25°):
// the deeper contact is kept, not both (integrate/contact_kernels.hpp). At a
// real corner both stand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support/scenario.hpp"

namespace blendem {
namespace {

constexpr double kR = 0.75e-3;

Vec3 force_on_bead(const std::vector<Shape>& shapes, Vec3 centre) {
  const Material mat = test::table1_material();
  Model model = test::model_with(mat, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01});
  model.gravity = {0, 0, 0};
  add_body(model, "wall", shapes, {-0.01, -0.01, -0.01}, {0.01, 0, 0.01});
  model.build_contact_laws();
  State state;
  const std::vector<Vec3> centres = {centre};
  add_particles(state.particles, model.materials, 0, centres);
  initialize(model, state);
  return state.particles.force[0];
}

TEST(ShallowCrease, TwoCoincidentPlanesPushAsOne) {
  const Vec3 at{0, kR - 1e-4, 0};  // 0.1 mm into the floor
  const Vec3 one = force_on_bead({half_space({0, 0, 0}, {0, 1, 0})}, at);
  const Vec3 two = force_on_bead({half_space({0, 0, 0}, {0, 1, 0}), half_space({0, 0, 0}, {0, 1, 0})}, at);
  EXPECT_GT(one.y, 0);
  EXPECT_EQ(two.y, one.y);
  // A plane tilted by 10°: a shallow crease, the deeper one alone.
  const Vec3 tilted{std::sin(0.1745), std::cos(0.1745), 0};
  const Vec3 crease = force_on_bead({half_space({0, 0, 0}, {0, 1, 0}), half_space({0, -2e-5, 0}, tilted)}, at);
  EXPECT_NEAR(norm(crease), norm(one), 1e-12 * norm(one));
}

TEST(ShallowCrease, ACornerKeepsBothContacts) {
  // Floor and a side wall at 90°, the bead 0.1 mm into each.
  const Vec3 at{-(kR - 1e-4), kR - 1e-4, 0};
  const Vec3 f = force_on_bead({half_space({0, 0, 0}, {0, 1, 0}), half_space({0, 0, 0}, {-1, 0, 0})}, at);
  const Vec3 floor_only = force_on_bead({half_space({0, 0, 0}, {0, 1, 0})}, at);
  EXPECT_NEAR(f.y, floor_only.y, 1e-12 * floor_only.y);
  EXPECT_NEAR(-f.x, floor_only.y, 1e-9 * floor_only.y);
  // 30° apart (cos 0.87 < cos 25°): both stand too.
  const Vec3 steep{std::sin(0.5236), std::cos(0.5236), 0};
  const Vec3 v = force_on_bead({half_space({0, 0, 0}, {0, 1, 0}), half_space({0, 0, 0}, steep)}, {0, kR - 1e-4, 0});
  EXPECT_GT(norm(v), 1.5 * norm(floor_only));
}

}  // namespace
}  // namespace blendem

// The Verlet list must find exactly the contacts that an O(N²) search finds,
// and the histories must survive rebuilds and re-sorts: a run through the
// engine equals a brute-force integration with a map of histories by id.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "blendem/integrate/contact_kernels.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

struct Reference {
  std::vector<Vec3> x, v, w, f, t;  // by id
  std::map<std::pair<unsigned, unsigned>, Vec3> springs;
};

void brute_force_forces(const Model& model, Reference& ref, double radius, double inv_mass) {
  const std::size_t n = ref.x.size();
  const ContactLaw& law = model.materials.pair(0, 0);
  for (std::size_t i = 0; i < n; ++i) {
    ref.f[i] = {};
    ref.t[i] = {};
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const Vec3 d = ref.x[i] - ref.x[j];
      const double dist = norm(d);
      auto key = std::make_pair(unsigned(i), unsigned(j));
      if (dist >= 2 * radius) {
        ref.springs.erase(key);
        continue;
      }
      const Vec3 nrm = (1.0 / dist) * d;
      ContactGeometry g{nrm, 2 * radius - dist,
                        (ref.v[i] + cross(ref.w[i], -radius * nrm)) - (ref.v[j] + cross(ref.w[j], radius * nrm)),
                        damping_coefficient(law, 1.0 / (2 * inv_mass))};
      const ContactForce c = evaluate_contact(law, g, model.time_step, ref.springs[key]);
      ref.f[i] += c.force;
      ref.t[i] += cross(-radius * nrm, c.tangential);
    }
  }
}

struct GasCase {
  Model model;
  State state;
};

GasCase random_dense_gas(unsigned seed, std::size_t n) {
  Material mat = test::table1_material();
  GasCase s;
  s.model = test::model_with(mat, {0, 0, 0}, {0.02, 0.02, 0.02});
  s.model.gravity = {0, 0, 0};
  s.model.neighbor.skin = 0.05e-3;  // small: many rebuilds
  s.model.neighbor.resort_every = 1;  // re-sort at every rebuild
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0.004, 0.016), vel(-0.5, 0.5), spin(-300, 300);
  std::vector<Vec3> x;
  // Random positions, keeping overlaps modest (below 10% of d).
  while (x.size() < n) {
    Vec3 r{pos(rng), pos(rng), pos(rng)};
    bool ok = true;
    for (const Vec3& o : x) ok = ok && norm(o - r) > 0.9 * mat.diameter;
    if (ok) x.push_back(r);
  }
  add_particles(s.state.particles, s.model.materials, 0, x);
  for (std::size_t i = 0; i < n; ++i) {
    s.state.particles.velocity[i] = {vel(rng), vel(rng), vel(rng)};
    s.state.particles.angular_velocity[i] = {spin(rng), spin(rng), spin(rng)};
  }
  return s;
}

TEST(VerletList, ForcesEqualBruteForceOnRandomDenseConfigurations) {
  for (unsigned seed : {1u, 2u, 3u}) {
    GasCase s = random_dense_gas(seed, 600);
    Reference ref;
    const ParticleStore& p = s.state.particles;
    ref.x = p.position, ref.v = p.velocity, ref.w = p.angular_velocity;
    ref.f.resize(p.size()), ref.t.resize(p.size());
    brute_force_forces(s.model, ref, p.radius[0], p.inv_mass[0]);
    initialize(s.model, s.state);
    ASSERT_GT(s.state.diagnostics.contacts, 300u);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const unsigned id = p.id[i];
      EXPECT_NEAR(norm(p.force[i] - ref.f[id]), 0, 1e-12 * (1 + norm(ref.f[id]))) << id;
      EXPECT_NEAR(norm(p.torque[i] - ref.t[id]), 0, 1e-15 * (1 + norm(ref.t[id]))) << id;
    }
  }
}

TEST(VerletList, HistoriesSurviveRebuildsAndResorts) {
  GasCase s = random_dense_gas(4, 500);
  Reference ref;
  {
    const ParticleStore& p = s.state.particles;
    ref.x = p.position, ref.v = p.velocity, ref.w = p.angular_velocity;
    ref.f.resize(p.size()), ref.t.resize(p.size());
  }
  const double R = s.state.particles.radius[0], inv_m = s.state.particles.inv_mass[0];
  const double inv_i = s.state.particles.inv_inertia[0], dt = s.model.time_step;
  brute_force_forces(s.model, ref, R, inv_m);
  initialize(s.model, s.state);
  const int steps = 300;
  for (int k = 0; k < steps; ++k) {
    step(s.model, s.state);
    for (std::size_t i = 0; i < ref.x.size(); ++i) {
      ref.v[i] += (0.5 * dt * inv_m) * ref.f[i];
      ref.w[i] += (0.5 * dt * inv_i) * ref.t[i];
      ref.x[i] += dt * ref.v[i];
    }
    brute_force_forces(s.model, ref, R, inv_m);
    for (std::size_t i = 0; i < ref.x.size(); ++i) {
      ref.v[i] += (0.5 * dt * inv_m) * ref.f[i];
      ref.w[i] += (0.5 * dt * inv_i) * ref.t[i];
    }
  }
  EXPECT_GT(s.state.rebuilds, 20u);
  const ParticleStore& p = s.state.particles;
  double worst_x = 0, worst_w = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    worst_x = std::max(worst_x, norm(p.position[i] - ref.x[p.id[i]]));
    worst_w = std::max(worst_w, norm(p.angular_velocity[i] - ref.w[p.id[i]]));
  }
  // Only the summation order differs: round-off, far below any physics.
  EXPECT_LT(worst_x, 1e-12);
  EXPECT_LT(worst_w, 1e-6);
  // The particles were in fact re-sorted.
  std::size_t moved = 0;
  for (std::size_t i = 0; i < p.size(); ++i) moved += p.id[i] != i;
  EXPECT_GT(moved, p.size() / 2);
}

}  // namespace
}  // namespace blendem

// The slice (SIMD) pair kernel against the scalar one, bit for bit, and both
// against every pair evaluated from each of its sides (Newton's third law
// kept by the reactions): random beads packed tight enough that most listed
// pairs touch, random velocities, spins and springs (some long enough to
// slide), every switch of the law, and a particle count that leaves the last
// slice part empty.
#include "blendem/integrate/pair_slice.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "blendem/particles/material.hpp"

namespace blendem {
namespace {

struct Setup {
  ParticleStore particles;
  MaterialTable materials;
  std::vector<std::uint32_t> offsets{0}, neighbors;
  std::vector<Vec3> springs;
  std::vector<Vec3> rolling_springs;  // EPSD's, one per entry (empty without)
};

Setup random_setup(unsigned types, bool polydisperse, DampingMass mass, bool clamp, unsigned seed,
                   double spread = 0.006, bool hertz = false, bool rolling = false, bool cohesion = false,
                   bool epsd = false) {
  Setup s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (unsigned t = 0; t < types; ++t) {
    Material m;
    m.diameter = 1.5e-3 * (1 + 0.3 * t);
    m.stiffness = 1000 * (1 + t);
    m.restitution = 0.9 - 0.2 * t;
    m.friction = 0.3 + 0.1 * t;
    m.youngs_modulus = 5e6 * (1 + t);  // S_t near the linear k at these overlaps: some contacts slide
    m.poisson_ratio = 0.25 + 0.05 * t;
    m.rolling_friction = 0.05 + 0.1 * t;
    m.cohesion_energy_density = 2e5 * (1 + t);  // k_c·A near the normal force at these overlaps
    s.materials.materials.push_back(m);
  }
  if (hertz) s.materials.contact_model = ContactModel::hertz_mindlin;
  if (rolling) s.materials.rolling = epsd ? RollingModel::epsd : RollingModel::constant;
  if (cohesion) s.materials.cohesion = CohesionModel::sjkr;
  s.materials.damping_mass = mass;
  s.materials.clamp_normal = clamp;
  s.materials.build_pair_laws();

  const std::size_t n = 403;  // not a whole number of slices, nor of lane windows
  ParticleStore& p = s.particles;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = static_cast<std::uint32_t>(i);
    p.type[i] = static_cast<std::uint16_t>(i % types);
    const Material& m = s.materials.materials[p.type[i]];
    const double scale = polydisperse ? 1 + 0.2 * u(rng) : 1.0;
    p.radius[i] = 0.5 * m.diameter * scale;
    p.inv_mass[i] = 1 / (m.mass() * scale * scale * scale);
    p.inv_inertia[i] = 1 / (m.inertia() * scale * scale * scale * scale * scale);
    p.position[i] = {spread * u(rng), spread * u(rng), spread * u(rng)};  // 0.006: most listed pairs overlap
    p.velocity[i] = {0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng)};
    p.angular_velocity[i] = {300 * u(rng), 300 * u(rng), 300 * u(rng)};
  }
  // Every pair closer than the sum of radii plus a skin, listed once, from the
  // lower index.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double reach = p.radius[i] + p.radius[j] + 0.3e-3;
      if (norm2(p.position[i] - p.position[j]) >= reach * reach) continue;
      s.neighbors.push_back(static_cast<std::uint32_t>(j));
      // A third with no spring, a third short, a third so long (k·s ≈ 1 N against
      // μ·F_N below 0.3 N) that the contact slides.
      const unsigned kind = rng() % 3;
      const double len = kind == 0 ? 0.0 : kind == 1 ? 2e-5 * std::abs(u(rng)) : 1e-3;
      s.springs.push_back({len * u(rng), len * u(rng), len * u(rng)});
      if (epsd) {  // likewise none, within the cap μ_r·R*·k_n·δ (some 10⁻⁶ N·m here), or far past it
        const unsigned roll = rng() % 3;
        const double size = roll == 0 ? 0.0 : roll == 1 ? 1e-7 * std::abs(u(rng)) : 1e-4;
        s.rolling_springs.push_back({size * u(rng), size * u(rng), size * u(rng)});
      }
    }
    s.offsets.push_back(static_cast<std::uint32_t>(s.neighbors.size()));
  }
  return s;
}

ParticleView view_of(ParticleStore& p) {
  return {p.type.data(),     p.radius.data(),   p.inv_mass.data(),
          p.position.data(), p.velocity.data(), p.angular_velocity.data(),
          p.force.data(),    p.torque.data(),   p.wall_set.data(),
          p.wall_pool.data(), nullptr};
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(Vec3 a, Vec3 b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }

// `uniform`: tell the kernel that every radius is the same when it is (as the
// step does), which takes its one-radius path.
void expect_slices_match_scalar(unsigned types, bool polydisperse, DampingMass mass, bool clamp, bool nominal,
                                bool uniform = true, bool hertz = false, bool rolling = false, bool cohesion = false,
                                bool epsd = false) {
  Setup s = random_setup(types, polydisperse, mass, clamp, 17 + types + 2 * polydisperse + 4 * clamp, 0.006, hertz,
                         rolling, cohesion, epsd);
  const std::size_t n = s.particles.size();
  NeighborList scalar_list, slice_list;
  scalar_list.history_width = slice_list.history_width = epsd ? kRollingHistory : kTangentialHistory;
  set_rows(s.offsets, s.neighbors, s.springs, scalar_list, {}, s.rolling_springs);
  set_rows(s.offsets, s.neighbors, s.springs, slice_list, {}, s.rolling_springs);
  ASSERT_EQ(slice_list.entry_count(), s.neighbors.size());

  PairSliceIn in;
  in.particles = view_of(s.particles);
  in.laws = s.materials.pair_law.data();
  in.type_count = types;
  in.particle_damping_mass = mass == DampingMass::particle;
  in.nominal_masses = nominal;
  in.uniform_radius = uniform && types == 1 && !polydisperse ? s.particles.radius[0] : 0;
  in.clamp_normal = clamp;
  in.hertz_mindlin = hertz;
  in.rolling = s.materials.rolling;
  in.cohesion = cohesion;
  in.dt = 1e-5;
  ASSERT_TRUE(load_slice_laws(in));

  // The scalar slices, on a copy of the particles (their forces are written).
  ParticleStore scalar_particles = s.particles;
  PairSliceIn scalar_in = in;
  scalar_in.particles = view_of(scalar_particles);
  scalar_in.list = scalar_list.view();
  // The slices, each lane a row.
  in.list = slice_list.view();
  SliceSums out, expected;
  std::size_t contacts = 0, apart = 0;
  std::vector<int> seen(n, 0);
  for (std::uint32_t slice = 0; slice < slice_list.slice_count(); ++slice) {
    evaluate_pair_slice_scalar(scalar_in, slice, expected);
    evaluate_pair_slice(in, slice, out);
    for (std::uint32_t l = 0; l < kSliceRows; ++l) {
      const std::uint32_t r = slice_list.lane_row[slice * kSliceRows + l];
      if (r == kNoRow) continue;
      ++seen[r];
      EXPECT_TRUE(same_bits(Vec3{out.fx[l], out.fy[l], out.fz[l]},
                            Vec3{expected.fx[l], expected.fy[l], expected.fz[l]})) << "row " << r;
      EXPECT_TRUE(same_bits(Vec3{out.tx[l], out.ty[l], out.tz[l]},
                            Vec3{expected.tx[l], expected.ty[l], expected.tz[l]})) << "row " << r;
      EXPECT_EQ(out.contacts[l], expected.contacts[l]) << "row " << r;
      EXPECT_TRUE(same_bits(out.deepest[l], expected.deepest[l])) << "row " << r;
      EXPECT_EQ(out.partner[l], expected.partner[l]) << "row " << r;
      contacts += out.contacts[l];
      // The rows' own sums on top of the reactions, as the step adds them.
      s.particles.force[r] += Vec3{out.fx[l], out.fy[l], out.fz[l]};
      s.particles.torque[r] += Vec3{out.tx[l], out.ty[l], out.tz[l]};
      scalar_particles.force[r] += Vec3{expected.fx[l], expected.fy[l], expected.fz[l]};
      scalar_particles.torque[r] += Vec3{expected.tx[l], expected.ty[l], expected.tz[l]};
    }
  }
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << "row " << i << " in a lane once";
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(same_bits(s.particles.force[i], scalar_particles.force[i])) << "force " << i;
    EXPECT_TRUE(same_bits(s.particles.torque[i], scalar_particles.torque[i])) << "torque " << i;
  }
  // Every slot's spring, padding included (which stays zero).
  ASSERT_EQ(slice_list.springs.size(), scalar_list.springs.size());
  for (std::size_t k = 0; k < slice_list.springs.size(); ++k)
    EXPECT_TRUE(same_bits(slice_list.springs[k], scalar_list.springs[k])) << "spring value " << k;
  std::size_t rolled = 0, at_cap = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = 0; k < scalar_list.row_length[i]; ++k) {
      const std::size_t e = scalar_list.slot(i, k);
      apart += norm2(scalar_list.spring(e)) == 0;
      const double m = norm(scalar_list.rolling_spring(e));
      if (!epsd || m == 0) continue;
      // The cap μ_r·R*·k_n·δ of this contact.
      const std::uint32_t j = scalar_list.neighbors[e];
      const double ri = s.particles.radius[i], rj = s.particles.radius[j];
      const double overlap = ri + rj - norm(s.particles.position[i] - s.particles.position[j]);
      const ContactLaw& law = s.materials.pair(s.particles.type[i], s.particles.type[j]);
      const double r_eff = ri * rj / (ri + rj);
      const double kn = hertz ? 4.0 / 3.0 * law.effective_modulus * std::sqrt(r_eff * overlap) : law.stiffness;
      const double cap = law.rolling_friction * r_eff * kn * overlap;
      ++rolled;
      EXPECT_LE(m, cap * (1 + 1e-12)) << "row " << i << " entry " << k;
      at_cap += m >= cap * (1 - 1e-12);
    }
  if (epsd) {  // the rolling springs are kept and advanced, within their caps, some at them
    EXPECT_GT(rolled, s.neighbors.size() / 3);
    EXPECT_GT(at_cap, s.neighbors.size() / 10);
    EXPECT_LT(at_cap, rolled);
  }
  // Both sides of the contact test are exercised.
  EXPECT_GT(contacts, s.neighbors.size() / 2);
  EXPECT_GT(apart, 0u);

  // Each pair from both of its sides, with its own copy of the spring (the
  // partner's the exact negative): each particle's total, summed in another
  // order, must agree to round-off with the half list's own sums and reactions.
  Setup fresh =
      random_setup(types, polydisperse, mass, clamp, 17 + types + 2 * polydisperse + 4 * clamp, 0.006, hertz, rolling,
                   cohesion, epsd);
  std::vector<std::uint32_t> both_offsets{0}, both_neighbors;
  std::vector<Vec3> both_springs, both_rolling;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j)
      for (std::uint32_t e = fresh.offsets[std::min(i, j)]; e < fresh.offsets[std::min(i, j) + 1]; ++e)
        if (fresh.neighbors[e] == std::max(i, j) && i != j) {
          both_neighbors.push_back(static_cast<std::uint32_t>(j));
          both_springs.push_back(i < j ? fresh.springs[e] : -fresh.springs[e]);
          if (epsd) both_rolling.push_back(i < j ? fresh.rolling_springs[e] : -fresh.rolling_springs[e]);
        }
    both_offsets.push_back(static_cast<std::uint32_t>(both_neighbors.size()));
  }
  NeighborList both;
  both.history_width = scalar_list.history_width;
  set_rows(both_offsets, both_neighbors, both_springs, both, {}, both_rolling);
  const ListView both_view = both.view();
  const ParticleView pv = view_of(fresh.particles);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 f, t;
    for (std::uint32_t k = 0; k < both.row_length[i]; ++k) {
      const std::size_t e = both.slot(i, k);
      const PairContact c = pair_contact_of(static_cast<std::uint32_t>(i), both.neighbors[e], e, pv, both_view,
                                            in.laws, types, in.particle_damping_mass, nominal, in.dt);
      if (c.touching) f += c.force, t += c.torque;
    }
    worst = std::max({worst, norm(f - s.particles.force[i]), 1e-3 * norm(t - s.particles.torque[i])});
    scale = std::max(scale, norm(f));
  }
  EXPECT_GT(scale, 0.01);  // newtons: the contacts are real
  EXPECT_LT(worst, 1e-12 * scale);
}

// Hertz–Mindlin: the same kernel with the law's coefficients (contact_law.hpp).
TEST(PairSlice, HertzMindlinOneRadiusBitwiseAsScalar) {
  expect_slices_match_scalar(1, false, DampingMass::effective, false, false, true, true);
}
TEST(PairSlice, HertzMindlinPolydisperseTwoMaterialsClampedBitwiseAsScalar) {
  expect_slices_match_scalar(2, true, DampingMass::effective, true, false, false, true);
}
TEST(PairSlice, HertzMindlinOneMaterialPolydisperseBitwiseAsScalar) {
  expect_slices_match_scalar(1, true, DampingMass::effective, false, false, false, true);
}

// The constant rolling torque on top of either law.
TEST(PairSlice, RollingResistanceOneRadiusBitwiseAsScalar) {
  expect_slices_match_scalar(1, false, DampingMass::effective, true, true, true, false, true);
}
TEST(PairSlice, RollingResistancePolydisperseTwoMaterialsBitwiseAsScalar) {
  expect_slices_match_scalar(2, true, DampingMass::effective, true, false, false, false, true);
}
TEST(PairSlice, RollingResistanceWithHertzMindlinBitwiseAsScalar) {
  expect_slices_match_scalar(1, false, DampingMass::effective, false, false, true, true, true);
  expect_slices_match_scalar(2, true, DampingMass::effective, false, false, false, true, true);
}

// The EPSD rolling spring–dashpot on either law, one radius and many, with cohesion.
TEST(PairSlice, EpsdRollingResistanceBitwiseAsScalar) {
  expect_slices_match_scalar(1, false, DampingMass::effective, false, false, true, true, true, false, true);
  expect_slices_match_scalar(2, true, DampingMass::effective, false, false, false, true, true, false, true);
  expect_slices_match_scalar(1, false, DampingMass::effective, true, true, true, false, true, false, true);
  expect_slices_match_scalar(2, true, DampingMass::particle, true, false, false, false, true, false, true);
  expect_slices_match_scalar(1, true, DampingMass::effective, false, false, false, true, true, true, true);
}

// The simplified JKR cohesion, alone and with rolling resistance, on either law.
TEST(PairSlice, CohesionBitwiseAsScalar) {
  expect_slices_match_scalar(1, false, DampingMass::effective, true, true, true, false, false, true);
  expect_slices_match_scalar(2, true, DampingMass::effective, false, false, false, true, false, true);
  expect_slices_match_scalar(1, false, DampingMass::effective, false, false, true, true, true, true);
  expect_slices_match_scalar(2, true, DampingMass::particle, true, false, false, false, true, true);
}

TEST(PairSlice, OneMaterialNominalMassesBitwiseAsScalar) {
  expect_slices_match_scalar(1, false, DampingMass::effective, true, true);
}
TEST(PairSlice, OneMaterialWithoutTheOneRadiusPathBitwiseAsScalar) {
  expect_slices_match_scalar(1, false, DampingMass::effective, true, true, false);
}
TEST(PairSlice, PolydisperseEffectiveMassBitwiseAsScalar) {
  expect_slices_match_scalar(1, true, DampingMass::effective, true, false);
}
TEST(PairSlice, PolydisperseParticleMassBitwiseAsScalar) {
  expect_slices_match_scalar(1, true, DampingMass::particle, true, false);
}
TEST(PairSlice, NoClampBitwiseAsScalar) { expect_slices_match_scalar(1, false, DampingMass::effective, false, true); }
TEST(PairSlice, TwoMaterialsBitwiseAsScalar) {
  expect_slices_match_scalar(2, false, DampingMass::effective, true, true);
  expect_slices_match_scalar(2, true, DampingMass::particle, true, false);
}
// The columns past a slice's touch width are skipped while their pairs are
// apart with zero springs (pair_slice.cpp): the results must be those of
// evaluating every column, bit for bit. Rows list their touching partners
// first, as a build does; in every other slice the touch width is set one
// short of the truth, so that some skipped-looking columns touch, and some
// pairs apart keep a spring: both must be evaluated after all.
TEST(PairSlice, ColumnsSkippedPastTheTouchWidthChangeNoBit) {
  blendem::Setup s = random_setup(1, false, DampingMass::effective, true, 91, 0.007);
  const ParticleStore& p = s.particles;
  const std::size_t n = p.size();
  std::vector<std::uint32_t> touching(n, 0);
  std::size_t kept_springs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t first = s.offsets[i], end = s.offsets[i + 1];
    auto touches = [&](std::uint32_t e) {
      const double reach = p.radius[i] + p.radius[s.neighbors[e]];
      return norm2(p.position[i] - p.position[s.neighbors[e]]) < reach * reach;
    };
    std::vector<std::pair<std::uint32_t, Vec3>> row;
    for (std::uint32_t e = first; e < end; ++e)
      if (touches(e)) row.push_back({s.neighbors[e], s.springs[e]}), ++touching[i];
    for (std::uint32_t e = first; e < end; ++e)
      if (!touches(e)) row.push_back({s.neighbors[e], e % 13 == 0 ? (++kept_springs, s.springs[e]) : Vec3{}});
    for (std::uint32_t q = 0; q < row.size(); ++q)
      s.neighbors[first + q] = row[q].first, s.springs[first + q] = row[q].second;
  }
  NeighborList every, skipping;
  set_rows(s.offsets, s.neighbors, s.springs, every);
  set_rows(s.offsets, s.neighbors, s.springs, skipping);
  ASSERT_EQ(every.view().touch_width, nullptr);
  skipping.touch_width.assign(skipping.slice_count(), 0);
  // Columns past the width: all apart with zero springs, or not; live by a touch alone.
  std::size_t skippable = 0, live_past = 0, touch_only = 0;
  for (std::size_t sl = 0; sl < skipping.slice_count(); ++sl) {
    std::uint32_t most = 0;
    for (std::uint32_t l = 0; l < kSliceRows; ++l)
      if (const std::uint32_t r = skipping.lane_row[sl * kSliceRows + l]; r != kNoRow)
        most = std::max(most, touching[r]);
    skipping.touch_width[sl] = most > 0 && sl % 2 ? most - 1 : most;
    const std::uint32_t width = (skipping.slice_start[sl + 1] - skipping.slice_start[sl]) / kSliceRows;
    for (std::uint32_t k = skipping.touch_width[sl]; k < width; ++k) {
      bool spring = false, touch = false;
      for (std::uint32_t l = 0; l < kSliceRows; ++l) {
        const std::size_t e = skipping.slice_start[sl] + k * kSliceRows + l;
        const std::uint32_t r = skipping.lane_row[sl * kSliceRows + l];
        const std::uint32_t row = r != kNoRow ? r : skipping.lane_row[sl * kSliceRows];
        const double reach = p.radius[row] + p.radius[skipping.neighbors[e]];
        const bool touches =
            skipping.neighbors[e] != row && norm2(p.position[row] - p.position[skipping.neighbors[e]]) < reach * reach;
        // A contact past the width is a new one (no spring yet), so that only its touch makes the column live.
        if (touches) set_spring(skipping.springs.data(), e, {}, 3), set_spring(every.springs.data(), e, {}, 3);
        spring = spring || norm2(skipping.spring(e)) != 0;
        touch = touch || touches;
      }
      skippable += !spring && !touch;
      live_past += spring || touch;
      touch_only += touch && !spring;
    }
  }
  EXPECT_GE(skippable, 3u);  // the skip is taken (5 columns with this seed)
  EXPECT_GE(live_past, 3u);  // and refused (10)
  EXPECT_GE(touch_only, 1u);
  EXPECT_GT(kept_springs, 0u);

  PairSliceIn in;
  in.laws = s.materials.pair_law.data();
  in.uniform_radius = p.radius[0];
  in.dt = 1e-5;
  ASSERT_TRUE(load_slice_laws(in));
  ParticleStore every_particles = s.particles, skipping_particles = s.particles;
  PairSliceIn every_in = in, skipping_in = in;
  every_in.particles = view_of(every_particles), every_in.list = every.view();
  skipping_in.particles = view_of(skipping_particles), skipping_in.list = skipping.view();
  ASSERT_NE(skipping_in.list.live_width, nullptr);
  // Every column from a slice's live width on holds zero springs, and, once
  // the kernel has set it, the width is not below the touch width (set_rows
  // measured it before the touch widths above were made up).
  auto expect_live_widths_bound_the_springs = [&](bool kernel_set) {
    for (std::size_t sl = 0; sl < skipping.slice_count(); ++sl) {
      if (kernel_set) {
        EXPECT_GE(skipping.live_width[sl], skipping.touch_width[sl]) << sl;
      }
      for (std::uint32_t e = skipping.slice_start[sl] + skipping.live_width[sl] * kSliceRows;
           e < skipping.slice_start[sl + 1]; ++e)
        EXPECT_EQ(norm2(skipping.spring(e)), 0.0) << "slice " << sl << " slot " << e;
    }
  };
  expect_live_widths_bound_the_springs(false);
  // Two steps, the beads moved between them, so that the second step's
  // columns past the (now tight) live widths see new contacts too.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::size_t touched_past_live = 0;
  for (int step = 0; step < 2; ++step) {
    SliceSums a, b;
    for (std::uint32_t sl = 0; sl < skipping.slice_count(); ++sl) {
      evaluate_pair_slice(every_in, sl, a);
      evaluate_pair_slice(skipping_in, sl, b);
      for (std::uint32_t l = 0; l < kSliceRows; ++l) {
        EXPECT_TRUE(same_bits(Vec3{a.fx[l], a.fy[l], a.fz[l]}, Vec3{b.fx[l], b.fy[l], b.fz[l]})) << sl << " " << l;
        EXPECT_TRUE(same_bits(Vec3{a.tx[l], a.ty[l], a.tz[l]}, Vec3{b.tx[l], b.ty[l], b.tz[l]})) << sl << " " << l;
        EXPECT_EQ(a.contacts[l], b.contacts[l]);
        EXPECT_TRUE(same_bits(a.deepest[l], b.deepest[l]));
        EXPECT_EQ(a.partner[l], b.partner[l]);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_TRUE(same_bits(every_particles.force[i], skipping_particles.force[i])) << "force " << i;
      EXPECT_TRUE(same_bits(every_particles.torque[i], skipping_particles.torque[i])) << "torque " << i;
    }
    for (std::size_t k = 0; k < every.springs.size(); ++k)
      EXPECT_TRUE(same_bits(every.springs[k], skipping.springs[k])) << "spring value " << k;
    expect_live_widths_bound_the_springs(true);
    if (step == 1) break;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 shift{2e-4 * u(rng), 2e-4 * u(rng), 2e-4 * u(rng)};
      every_particles.position[i] += shift, skipping_particles.position[i] += shift;
    }
    for (std::size_t sl = 0; sl < skipping.slice_count(); ++sl)
      for (std::uint32_t e = skipping.slice_start[sl] + skipping.live_width[sl] * kSliceRows;
           e < skipping.slice_start[sl + 1]; ++e) {
        const std::uint32_t r = skipping.lane_row[sl * kSliceRows + (e - skipping.slice_start[sl]) % kSliceRows];
        const std::uint32_t j = skipping.neighbors[e];
        const double reach = p.radius[r == kNoRow ? j : r] + p.radius[j];
        touched_past_live += r != kNoRow && j != r &&
                             norm2(skipping_particles.position[r] - skipping_particles.position[j]) < reach * reach;
      }
  }
  EXPECT_GE(touched_past_live, 1u);  // a new contact past the live width was found by its touch alone
}

TEST(PairSlice, MoreMaterialsThanTheSlicesTakeFallsBack) {
  PairSliceIn in;
  MaterialTable table;
  table.materials.resize(5);
  table.build_pair_laws();
  in.laws = table.pair_law.data();
  in.type_count = 5;
  EXPECT_FALSE(load_slice_laws(in));
}

}  // namespace
}  // namespace blendem

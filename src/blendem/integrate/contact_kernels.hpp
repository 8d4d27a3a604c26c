#pragma once
// The contact kernels of one particle: a pair's contact (pair_contact_of)
// and a bead against one body's shapes (wall_forces_of), both through the one
// contact law (contact/contact_law.hpp). Plain pointers and numbers in, sums
// out: the loops around them (pair_phase.cpp, pair_slice.cpp, wall_phase.cpp)
// are the host's, and a device build would call the same functions.
#include <cstdint>

#include "blendem/contact/contact_law.hpp"
#include "blendem/neighbor/verlet_list.hpp"
#include "blendem/core/host_device.hpp"
#include "blendem/particles/particle_store.hpp"
#include "blendem/walls/body.hpp"
#include "blendem/walls/shape.hpp"

namespace blendem {

// The arrays never overlap one another; __restrict lets the compiler keep
// values in registers across the stores into the springs.
struct ParticleView {
  const std::uint16_t* __restrict type;
  const double* __restrict radius;
  const double* __restrict inv_mass;
  const Vec3* __restrict position;
  const Vec3* __restrict velocity;
  const Vec3* __restrict angular_velocity;
  Vec3* __restrict force;
  Vec3* __restrict torque;
  const std::uint32_t* __restrict wall_set;  // per particle, into wall_pool (ParticleStore)
  WallSlots* __restrict wall_pool;
  // With EPSD: the rolling springs of each wall set, beside wall_pool (null otherwise).
  WallRolling* __restrict wall_rolling;
};

// One pair's contact, seen from row i (the pair's entry lists partner j > i).
struct PairContact {
  bool touching = false;
  Vec3 force;            // on i; j takes −force
  Vec3 torque;           // on i
  Vec3 partner_torque;   // on j
  double overlap_fraction = -1;  // of the smaller diameter; −1 when apart
};

// The contact of entry e (row i, partner j), advancing its tangential spring
// (zeroed when the pair is apart). With `nominal_masses` every particle has
// its material's mass, and η comes precomputed from the law.
BLENDEM_HD inline PairContact pair_contact_of(std::uint32_t i, std::uint32_t j, std::size_t e, const ParticleView& p,
                                              const ListView& list, const ContactLaw* __restrict pair_law,
                                              unsigned type_count, bool particle_damping_mass, bool nominal_masses,
                                              double dt) {
  PairContact out;
  const double Ri = p.radius[i], Rj = p.radius[j];
  const Vec3 d = p.position[i] - p.position[j];
  const double reach = Ri + Rj;
  const double dist2 = norm2(d);
  const unsigned width = list.history_width;
  if (dist2 >= reach * reach || i == j) {  // a slot that pads the row lists the row itself
    set_spring(list.springs, e, Vec3{}, width);  // the contact opened: forget its history
    if (width == kRollingHistory) set_spring(list.springs, e, Vec3{}, width, 3);
    return out;
  }
  const double dist = std::sqrt(dist2);
  const Vec3 n = (1.0 / dist) * d;
  const ContactLaw& law = pair_law[p.type[i] * type_count + p.type[j]];
  ContactGeometry g;
  g.normal = n;
  g.overlap = reach - dist;
  const double li = contact_lever(Ri, g.overlap, law.liggghts_tangential);
  const double lj = contact_lever(Rj, g.overlap, law.liggghts_tangential);
  g.relative_velocity = (p.velocity[i] + cross(p.angular_velocity[i], -li * n)) -
                        (p.velocity[j] + cross(p.angular_velocity[j], lj * n));
  const bool hertz = law.model == ContactModel::hertz_mindlin, rolling = law.rolling != RollingModel::none;
  if (hertz || rolling) g.effective_radius = Ri * Rj / reach;
  if (rolling) g.relative_spin = p.angular_velocity[i] - p.angular_velocity[j];
  const bool epsd = law.rolling == RollingModel::epsd && width == kRollingHistory;
  if (epsd) g.rolling_inertia = rolling_inertia(p.inv_mass[i], Ri, p.inv_mass[j], Rj);
  if (hertz)  // the law's own γ, from m* (no η)
    g.effective_mass = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
  else if (nominal_masses)
    g.damping = law.nominal_damping;
  else
    g.damping = damping_coefficient(law, particle_damping_mass ? 0.5 * (1.0 / p.inv_mass[i] + 1.0 / p.inv_mass[j])
                                                               : 1.0 / (p.inv_mass[i] + p.inv_mass[j]));
  if (law.cohesion != CohesionModel::none) g.cohesion_area = sjkr_pair_area(dist, Ri, Rj);
  Vec3 spring = spring_at(list.springs, e, width);
  Vec3 rolling_spring = epsd ? spring_at(list.springs, e, width, 3) : Vec3{};
  const ContactForce f = evaluate_contact(law, g, dt, spring, epsd ? &rolling_spring : nullptr);
  set_spring(list.springs, e, spring, width);
  if (epsd) set_spring(list.springs, e, rolling_spring, width, 3);
  out.touching = true;
  out.force = f.force;
  out.torque = cross(-li * n, f.tangential);
  out.partner_torque = -cross(lj * n, f.tangential);
  if (rolling) out.torque += f.rolling_torque, out.partner_torque -= f.rolling_torque;
  out.overlap_fraction = g.overlap / (2.0 * (Ri < Rj ? Ri : Rj));
  return out;
}

struct WallTerms {
  Vec3 force, torque;
  std::uint32_t contacts = 0;
  std::uint32_t lost_histories = 0;
  double max_overlap_fraction = 0;
  std::uint32_t max_overlap_shape = 0;  // global shape index of the deepest wall contact
};

// Contacts of particle i with every shape of one body at pose `pose`. Adds the
// body's share of the load into `load`.
// Two shapes of one body that touch a bead with normals closer than this
// (cos 25°) meet in a shallow crease, or nearly coincide (two rods fused side
// by side): one surface, which two contacts would push twice. The deeper
// contact is kept. At a real corner (a box's 90°, a V of 67° between two
// rods) the normals differ more and both contacts stand.
inline constexpr double kShallowCreaseCos = 0.9063077870366499;
inline constexpr int kMaxBodyTouches = 8;  // shapes of one body a bead touches at once, at most (beyond: all kept)

template <class Load>
BLENDEM_HD inline void wall_forces_of(std::uint32_t i, const ParticleView& p, const Shape* shapes,
                                      const SdfGridView* grids, unsigned first_shape, unsigned shape_count, const BodyPose& pose,
                                      bool moving, const ContactLaw& law, bool nominal_masses, double dt,
                                      WallTerms& out, Load& load) {
  const Vec3 r = p.position[i];
  const double R = p.radius[i];
  WallSlots& slots = p.wall_pool[p.wall_set[i]];  // the caller gave the bead a set
  const Vec3 r_body = to_body_frame(pose, moving, r);
  const bool holds_springs = !slots.empty();
  // The contact with shape s at signed distance d, normal n (world frame).
  const auto apply = [&](unsigned s, double d, Vec3 n) {
    const Vec3 contact_point = r - d * n;
    const Vec3 arm = contact_point - pose.axis_point;
    const Vec3 wall_velocity = moving ? cross(pose.angular_velocity, arm) : Vec3{};
    ContactGeometry g;
    g.normal = n;
    g.overlap = R - d;
    const double lever = contact_lever(R, g.overlap, law.liggghts_tangential);
    g.relative_velocity = (p.velocity[i] + cross(p.angular_velocity[i], -lever * n)) - wall_velocity;
    if (law.model == ContactModel::hertz_mindlin)  // the law's own γ, from m* (no η)
      g.effective_mass = 1.0 / p.inv_mass[i];
    else
      g.damping = nominal_masses ? law.nominal_damping : damping_coefficient(law, 1.0 / p.inv_mass[i]);
    g.effective_radius = R;
    if (law.rolling != RollingModel::none)
      g.relative_spin = moving ? p.angular_velocity[i] - pose.angular_velocity : p.angular_velocity[i];
    if (law.rolling == RollingModel::epsd) g.rolling_inertia = rolling_inertia(p.inv_mass[i], R, 0.0, 1.0);
    if (law.cohesion != CohesionModel::none) g.cohesion_area = sjkr_wall_area(R, d);
    WallRolling* rolling = p.wall_rolling ? &p.wall_rolling[p.wall_set[i]] : nullptr;
    const int k = wall_slot_for(slots, static_cast<std::int16_t>(s), rolling);
    Vec3 scratch, rolling_scratch;
    Vec3& spring = k >= 0 ? slots.spring[k] : scratch;
    if (k < 0) ++out.lost_histories;
    Vec3* rolling_spring = rolling ? (k >= 0 ? &rolling->spring[k] : &rolling_scratch) : nullptr;
    const ContactForce f = evaluate_contact(law, g, dt, spring, rolling_spring);
    out.force += f.force;
    out.torque += cross(-lever * n, f.tangential);
    if (law.rolling != RollingModel::none) out.torque += f.rolling_torque;
    ++out.contacts;
    const double fraction = g.overlap / (2.0 * R);
    if (fraction > out.max_overlap_fraction) {
      out.max_overlap_fraction = fraction;
      out.max_overlap_shape = s;
    }
    load.force -= f.force;
    load.torque += dot(cross(arm, f.force), pose.axis);
    load.power += dot(f.force, wall_velocity);
    if (law.rolling != RollingModel::none) {  // the couple on the bead, from the body
      load.torque += dot(f.rolling_torque, pose.axis);
      if (moving) load.power += dot(f.rolling_torque, pose.angular_velocity);
    }
  };
  // First the shapes the bead touches, with their normals; then each contact
  // unless a deeper one of the same body shares its surface.
  unsigned touched[kMaxBodyTouches];
  double distance[kMaxBodyTouches];
  Vec3 normal[kMaxBodyTouches];
  int count = 0;
  for (unsigned s = first_shape; s < first_shape + shape_count; ++s) {
    if (beyond_bounds(shapes[s], r_body, R)) {  // φ ≥ R: what sampling would find, unsampled
      if (holds_springs) release_wall_slot(slots, static_cast<std::int16_t>(s));
      continue;
    }
    const DistanceSample sample = sample_shape(shapes[s], grids, r_body);
    if (sample.distance >= R) {
      release_wall_slot(slots, static_cast<std::int16_t>(s));
      continue;
    }
    const double glen = norm(sample.gradient);
    Vec3 n = (1.0 / glen) * sample.gradient;
    if (moving) n = pose.rotation * n;
    if (count == kMaxBodyTouches) {  // more than any body makes: kept without the crease test
      apply(s, sample.distance, n);
      continue;
    }
    touched[count] = s;
    distance[count] = sample.distance;
    normal[count] = n;
    ++count;
  }
  for (int k = 0; k < count; ++k) {
    bool shadowed = false;
    for (int m = 0; m < count && !shadowed; ++m)
      shadowed = m != k && dot(normal[k], normal[m]) > kShallowCreaseCos &&
                 (distance[m] < distance[k] || (distance[m] == distance[k] && m < k));
    if (shadowed)
      release_wall_slot(slots, static_cast<std::int16_t>(touched[k]));
    else
      apply(touched[k], distance[k], normal[k]);
  }
}

}  // namespace blendem

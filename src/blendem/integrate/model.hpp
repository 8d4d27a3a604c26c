#pragma once
// The model: everything a case fixes before the run (materials, bodies and
// their shapes, Δt, gravity, neighbor and guard settings). Kernels read it by
// const reference; it never changes during a run.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "blendem/particles/material.hpp"
#include "blendem/walls/body.hpp"

namespace blendem {

struct NeighborSettings {
  double skin = 0.15e-3;        // m, extra reach of the list beyond contact
  unsigned resort_every = 20;   // re-sort the particles every this many rebuilds (0: never)
  // Skip a body's shapes for a bead that was far from them at the last list
  // build and cannot have come close since (a bound, so results do not change).
  bool wall_cull = true;
};

// Runtime guards: the step stops with a diagnostic when one trips.
// Overlaps: a contact deeper than max_overlap_fraction (of the smaller
// diameter) is a pinch that soft springs allow (a bead caught by a blade
// against a wall, for as long as the blade carries it): it is reported, and
// the run stops at once beyond hard_overlap_fraction, where a bead's centre
// nears the wall's surface or the partner's and the contact is no longer a
// contact; with a finite overlap_hold, also when the deepest overlap stays
// beyond max_overlap_fraction for longer than that (docs/GUARDS.md).
struct GuardSettings {
  double max_overlap_fraction = 0.2;
  double overlap_hold = INFINITY;      // s; infinite: never stop on a held overlap alone
  double hard_overlap_fraction = 0.5;
  double report_overlap_fraction = 0.1;  // deeper ones are located in run.log
  double max_speed = 50;                 // m/s
};

struct Model {
  MaterialTable materials;
  std::vector<Shape> shapes;              // body frame; bodies own ranges of it
  std::vector<Body> bodies;
  // Baked SDFs: the owners, shared so that copies of a model share the data,
  // and the views that kernels read (grids[k] views grid_store[k]).
  std::vector<std::shared_ptr<const SdfGrid>> grid_store;
  std::vector<SdfGridView> grids;
  std::vector<ContactLaw> wall_law;       // [body * material count + type]
  double time_step = 1e-5;                // s
  Vec3 gravity{0, -9.81, 0};              // m/s²
  NeighborSettings neighbor;
  GuardSettings guards;
  Vec3 domain_min, domain_max;            // m, where the cell grid lies

  const ContactLaw& wall(unsigned body, unsigned type) const {
    return wall_law[body * materials.count() + type];
  }
  // Adds a grid and returns its index for Shape::grid.
  std::uint32_t add_grid(std::shared_ptr<const SdfGrid> grid) {
    grids.push_back(grid->view());
    grid_store.push_back(std::move(grid));
    return static_cast<std::uint32_t>(grids.size() - 1);
  }
  // Fills wall_law and the pair laws from materials and bodies; call after
  // changing either.
  void build_contact_laws();
};

// The box a bed is measured in: the first container body's bounds, or the
// domain when there is none.
void container_box(const Model& model, Vec3& lo, Vec3& hi);

// Appends a body made of `shapes` and returns its index. Bounds are what the
// caller gives (m, world frame at rest). Call Model::build_contact_laws after.
unsigned add_body(Model& model, std::string name, const std::vector<Shape>& shapes, Vec3 bounds_min,
                  Vec3 bounds_max);

// Signed distance of the union of a body's shapes (minimum), world frame, at rest.
double body_distance_at_rest(const Model& model, unsigned body, Vec3 r_world);

}  // namespace blendem

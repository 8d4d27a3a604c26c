#pragma once
// The groups of beads of a case file: [[particles]] (each a material, a count,
// mass or mass fraction, a size, where it starts) and [placement], the lattice
// they share. cases/reference.toml lists the keys.
#include <vector>

#include "blendem/fill/placement.hpp"
#include "blendem/io/case_table.hpp"
#include "blendem/particles/material.hpp"

namespace blendem {

// Whether the case gives its beads as groups ([[material]] or [[particles]]).
bool has_bead_groups(const CaseTable& root);

struct BeadGroups {
  std::vector<ParticleGroup> groups;  // group k is of type k
  double smallest = 0, largest = 0;   // m, of any bead
  double largest_in_bed = 0;          // m, of the groups on the common lattice (not in a box)
  double volume_mean = 0;             // m, (E[d³])^(1/3) over all the beads
  std::size_t count = 0;
};

// [contact], [[material]], [[interaction]] and [[particles]]: fills `table`
// with one material per group (its diameter the group's volume-mean) and its
// wall materials (every [[material]]).
BeadGroups read_bead_groups(CaseTable& root, MaterialTable& table);

// [placement]: the lattice the groups share, its region by default the domain.
void read_placement(CaseTable& root, ParticleSpec& spec, Vec3 domain_lo, Vec3 domain_hi, double largest);

}  // namespace blendem

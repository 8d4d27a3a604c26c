#pragma once
// The beads' materials in a case file: the single [material] table, or the
// [[material]] list with [contact] (the laws every pair shares) and
// [[interaction]] (values calibrated for a pair). The groups of beads made of
// them are io/case_groups.hpp's. cases/reference.toml lists the keys.
#include <string>
#include <vector>

#include "blendem/io/case_table.hpp"
#include "blendem/particles/material.hpp"

namespace blendem {

// [material]: one material, with the laws' switches in the same table.
Material read_material(CaseTable& t, MaterialTable& table);

// The materials of a case of groups: [[material]] with [contact] (the
// switches into `table`), or one [material] (its laws in it), or none
// (Table 1's glass).
std::vector<Material> read_material_list(CaseTable& root, MaterialTable& table);
// [[interaction]]: into table.interactions, naming table.wall_materials.
void read_interactions(CaseTable& root, MaterialTable& table);

// 'a', 'b', ... for messages.
std::string names_of(const std::vector<Material>& list);
// The index of the material `name`, or a failure on `key` naming the known ones.
int material_index(CaseTable& t, const std::string& key, const std::string& name, const std::vector<Material>& list);

}  // namespace blendem

#pragma once
// Where the deepest contacts are, in words for run.log and numbers for
// summary.json: the bead and its partner, how far each lies from every body's
// surface and from each turning body's axis, so that a pinch can be placed
// (a blade's edge, the gap between a blade and the casing, two beads jammed).
#include <nlohmann/json.hpp>
#include <string>

#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// "18.7% of d at t = 0.1234 s (step 12340): bead 5 at (…) mm – wall 'blade' …;
// bead 5: 0.12 mm from 'casing', −0.28 mm from 'blade', 55.1 mm from the axis of 'blade'"
std::string describe_overlap(const Model& model, const OverlapRecord& r);

// The same as a JSON object (lengths in m).
nlohmann::json overlap_json(const Model& model, const OverlapRecord& r);

}  // namespace blendem

#pragma once
// Particles where none can be: inside wall material (φ < 0 for some body at its
// current pose) or outside the bounds of a container body. They are counted and
// reported, never deleted. Of a rank's part, its own beads.
#include <cstddef>

#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

std::size_t count_leaks(const Model& model, const State& state);

}  // namespace blendem

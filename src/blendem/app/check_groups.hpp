#pragma once
// `blendem check`'s lines for a case of bead groups ([[particles]]).
#include "blendem/io/case_file.hpp"

namespace blendem {

// Each group, each pair's and each wall's law, the time-step criteria.
void print_bead_groups(const Case& c);

}  // namespace blendem

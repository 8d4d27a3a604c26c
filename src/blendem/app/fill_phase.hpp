#pragma once
// Before the mixing of a new run: settle the bed (when the case has [fill]),
// report it and label it (SPEC §5, steps 1 and 2).
#include <nlohmann/json.hpp>
#include <string>

#include "blendem/fill/bed_report.hpp"
#include "blendem/fill/median_labels.hpp"
#include "blendem/integrate/state.hpp"
#include "blendem/io/case_file.hpp"

namespace blendem {

// Writes fill.json and labels.bin into `out_dir` and returns what fill.json
// holds. Throws StepFault when the bed does not come to rest in time.
nlohmann::json prepare_bed(const Case& c, State& state, const std::string& out_dir, BedLabels& labels);

}  // namespace blendem

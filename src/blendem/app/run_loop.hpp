#pragma once
#include <nlohmann/json.hpp>

#include "blendem/fill/bed_report.hpp"
#include "blendem/fill/median_labels.hpp"
// The loop of `blendem run`: steps, outputs, checkpoints, signals, summary.
#include <cstdint>
#include <string>

#include "blendem/app/commands.hpp"
#include "blendem/integrate/state.hpp"
#include "blendem/io/case_file.hpp"

namespace blendem {

struct RunSetup {
  Case run_case;
  std::string out_dir;
  State state;                  // placed (new run) or read from the checkpoint
  std::uint64_t case_hash = 0;  // of the run folder's case.toml
  bool resumed = false;
  int threads = 1;
  nlohmann::json fill;          // fill.json: the settled bed's report
  BedLabels labels;             // labels.bin: the classifications of t = 0
};

int run_loop(RunSetup& setup, const RunOptions& options);

}  // namespace blendem

#pragma once
// A study's cases as jobs of a Slurm cluster (`blendem study --scheduler
// slurm`) and the state of each (`--status`). Each case is one batch job
// running `blendem run` (fresh, or --resume of its folder), which checkpoints
// on the SIGTERM that Slurm sends before its time limit; one more job, after
// them all, builds the reports (`blendem study --report`). The jobs' ids are
// kept in OUT/slurm/jobs.json, so that a second submission skips the cases
// still queued or running, resumes the stopped ones and reruns none that
// finished.
#include <filesystem>
#include <string>
#include <vector>

#include "blendem/study/study_plan.hpp"

namespace blendem {

struct StudyJob {
  std::string name, case_file;
  std::filesystem::path out;  // the case's run folder
  enum class Action { skip, resume, fresh } action = Action::fresh;
};

// Submits the cases to run (action resume or fresh) that are not queued or
// running already, then the report job. Returns the exit code (2 with one
// line naming the command when Slurm cannot be reached; what was submitted
// before stays recorded).
int submit_study_to_slurm(const StudyPlan& plan, const std::string& study_file, const std::filesystem::path& out,
                          const std::vector<StudyJob>& jobs, int threads);

// Prints each case's state: from its run folder (finished, stopped with a
// checkpoint, failed, not started) and, where the study was submitted, its
// job's (queued, running). Returns the exit code.
int print_study_status(const std::string& study_name, const std::filesystem::path& out,
                       const std::vector<StudyJob>& jobs);

}  // namespace blendem

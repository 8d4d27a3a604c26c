#pragma once
// A study file (STUDY.toml) turned into the list of cases to run: explicit case
// files, and/or a matrix of values for any case keys over a base case (every
// combination). Each matrix case is written out as a case file of its own.
#include <cstddef>
#include <string>
#include <vector>

namespace blendem {

struct StudyCase {
  std::string name;  // the run folder's name, unique in the study
  std::string file;  // the case file to run (absolute); empty for a matrix case until it is written
  std::string text;  // its TOML text (a matrix case; empty for an explicit one)
};

struct StudyPlan {
  std::string name, file;
  int parallel = 1;   // cases at a time
  int threads = 1;    // OpenMP threads of each case
  std::vector<StudyCase> cases;
};

// A study expands to at most this many cases; more is refused before any
// file is written (split it into several studies).
inline constexpr std::size_t kMaxStudyCases = 1000;

// Reads and checks the study file. Throws InputError naming the file, line and key.
StudyPlan read_study(const std::string& file);

}  // namespace blendem

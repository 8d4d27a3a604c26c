// `blendem check` on the coarse-grained paper case prints the coarse system and
// the mixer's clearances in original and coarse beads, marking the gaps that
// admit the original beads but are under three coarse beads wide; on a plain
// case, the gaps narrower than a bead.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace {

std::string check_output(const std::string& case_file, int& code) {
  const std::string cmd = std::string(BLENDEM_EXE) + " check " + case_file + " 2>/dev/null";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (pipe && std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int status = pipe ? ::pclose(pipe) : -1;
  code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

std::string line_with(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) return "";
  const auto start = text.rfind('\n', at) + 1;
  return text.substr(start, text.find('\n', at) - start);
}

TEST(CheckOutput, CoarseGrainedMixerListsItsClearances) {
  int code = -1;
  const std::string out = check_output(std::string(BLENDEM_SOURCE_DIR) + "/cases/paper-cg/base.toml", code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("coarse grain       l = 3"), std::string::npos) << out;
  // 8 mm to the trough: 5.3 beads of 1.5 mm, 1.8 of 4.5 mm — marked.
  const std::string trough = line_with(out, "outer ribbons to the casing");
  EXPECT_NE(trough.find("8 mm"), std::string::npos) << trough;
  EXPECT_NE(trough.find("under 3 coarse beads"), std::string::npos) << trough;
  // 1 mm to the end walls admits no bead at all — not marked.
  const std::string ends = line_with(out, "ribbon ends to the end walls");
  EXPECT_NE(ends.find("1 mm"), std::string::npos) << ends;
  EXPECT_EQ(ends.find("under 3 coarse beads"), std::string::npos) << ends;
  // 21 mm to the shaft: 4.7 coarse beads — not marked.
  EXPECT_EQ(line_with(out, "inner ribbons to the shaft").find("under 3"), std::string::npos);
}

// The plain paper case lists them in beads, and marks the 1 mm slot at the end
// walls where its deepest contacts are (docs/GUARDS.md): (1.5 − 1)/1.5 of d.
TEST(CheckOutput, MixerMarksTheGapsNarrowerThanABead) {
  int code = -1;
  const std::string out = check_output(std::string(BLENDEM_SOURCE_DIR) + "/cases/paper/case_3-3.toml", code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("clearances         (gap: beads across)"), std::string::npos) << out;
  const std::string ends = line_with(out, "ribbon ends to the end walls");
  EXPECT_NE(ends.find("1 mm:  0.67  <- narrower than a bead: one caught there overlaps its faces by 33.3% of d"),
            std::string::npos)
      << ends;
  EXPECT_EQ(line_with(out, "outer ribbons to the casing").find("narrower"), std::string::npos);
}

}  // namespace

// What may become a run folder, and who writes it (issue 30): a case's name is
// a plain folder name, the case file a text file of bounded size, the thread
// count within reason, a message quotes little of the user's text, and one
// process writes a folder at a time. Each refusal is one line, exit 2, with
// nothing written.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "stopped_process.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kExe = BLENDEM_EXE;
const std::string kReference = BLENDEM_SOURCE_DIR "/cases/reference.toml";

struct Outcome {
  int code = -1;
  std::string err;
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The reference case with the first occurrence of `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string text = read_all(kReference);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string with_name(const std::string& name) { return edited("name = \"reference\"", "name = \"" + name + "\""); }

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof set, &set);
  return CPU_COUNT(&set);
}

class RunFolder : public ::testing::Test {
 protected:
  // The runs start in `work`, so that out/NAME and ../ land in the test's own folders.
  fs::path top = fs::temp_directory_path() / ("blendem_folder_" + std::to_string(::getpid()));
  fs::path work = top / "a" / "b";
  void SetUp() override {
    fs::remove_all(top);
    fs::create_directories(work);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(top);
  }

  Outcome run(const std::string& args, const std::string& env = "") const {
    const std::string errfile = (top / "stderr.txt").string();
    const std::string cmd =
        "cd '" + work.string() + "' && " + env + " " + kExe + " " + args + " >/dev/null 2>" + errfile;
    const int status = std::system(cmd.c_str());
    Outcome o;
    o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.err = read_all(errfile);
    return o;
  }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = work / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }
  // Every file under `top` (the runs' own stderr aside).
  std::vector<std::string> files() const {
    std::vector<std::string> all;
    for (const auto& e : fs::recursive_directory_iterator(top))
      if (e.path().filename() != "stderr.txt") all.push_back(fs::relative(e.path(), top).string());
    std::sort(all.begin(), all.end());
    return all;
  }
  static void expect_one_line(const Outcome& o, const std::string& needle, std::size_t longest = 400) {
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << o.err.substr(0, 2000);
    ASSERT_FALSE(o.err.empty());
    EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << "not one line: " << o.err.substr(0, 2000);
    EXPECT_LE(o.err.size(), longest) << o.err.substr(0, 2000);
  }
  // `check` and `run` of the same text both refuse it, and the run writes nothing.
  void expect_refused(const std::string& text, const std::string& needle) {
    const fs::path file = write("case.toml", text);
    const std::vector<std::string> before = files();
    expect_one_line(run("check case.toml"), needle);
    expect_one_line(run("run case.toml -q"), needle);
    EXPECT_EQ(files(), before) << "the refused run wrote something";
  }
};

TEST_F(RunFolder, ANameThatIsAPathOrNoNameIsRefused) {
  for (const std::string name : {"../../x", "a/b", "/tmp/x", "", ".", "..", ".hidden", "-rf", "two words", "tab\\t",
                                 "bell\\u0007", "caf\\u00e9"}) {
    SCOPED_TRACE(name);
    expect_refused(with_name(name), "name");
  }
  EXPECT_FALSE(fs::exists(top / "x"));
  EXPECT_FALSE(fs::exists(work / "out"));
}

TEST_F(RunFolder, ANameLongerThanAFolderNameMayBeIsRefusedByCheckAsByRun) {
  expect_refused(with_name(std::string(101, 'n')), "at most 100");
  expect_refused(with_name(std::string(300, 'n')), "at most 100");
  write("case.toml", with_name(std::string(100, 'n')));
  EXPECT_EQ(run("check case.toml").code, 0);
}

TEST_F(RunFolder, TheFileNameIsTheNameWhenThereIsNoneAndIsCheckedToo) {
  const std::string text = edited("name = \"reference\"", "# no name");
  write("two words.toml", text);
  const Outcome o = run("check 'two words.toml'");
  expect_one_line(o, "from the file's name");
  EXPECT_NE(o.err.find("give name ="), std::string::npos) << o.err;
  write("plain_name+1.toml", text);
  EXPECT_EQ(run("check plain_name+1.toml").code, 0);
}

TEST_F(RunFolder, AMessageQuotesAtMostEightyCharactersOfTheUsersText) {
  const std::string huge(3'000'000, 'q');
  expect_refused(with_name(huge), "3000000 characters");
  // An unknown key, a choice, a unit: each as long.
  expect_refused(edited("diameter =", huge + " = 1\ndiameter ="), "unknown key");
  expect_refused(edited("\"effective\"", "\"" + huge + "\""), "is not one of");
  expect_refused(edited("diameter = \"1.5 mm\"", "diameter = \"1.5 " + huge + "\""), "unknown unit");
  expect_refused(edited("diameter = \"1.5 mm\"", "diameter = \"" + huge + "\""), "does not start with a number");
  // Control bytes are shown as such, not written to the terminal.
  const fs::path file = write("case.toml", edited("\"effective\"", "\"bad\\u0007\\u001b[2J\""));
  const Outcome o = run("check case.toml");
  expect_one_line(o, "'bad\\x07\\x1B[2J'");
}

TEST_F(RunFolder, AFolderADeviceOrAnOversizedFileAsTheCaseIsRefused) {
  fs::create_directories(work / "folder.toml");
  expect_one_line(run("check folder.toml"), "is a folder, not a case file");
  expect_one_line(run("run folder.toml -q"), "is a folder, not a case file");
  expect_one_line(run("check /dev/zero"), "not a regular file");
  expect_one_line(run("run /dev/zero -q"), "not a regular file");
  expect_one_line(run("check /dev/null"), "not a regular file");
  write("huge.toml", read_all(kReference) + "# " + std::string(5u << 20, 'x') + "\n");
  expect_one_line(run("check huge.toml"), "a case file has at most 4194304");
  expect_one_line(run("run huge.toml -q"), "a case file has at most 4194304");
  expect_one_line(run("check missing.toml"), "no such case file");
  EXPECT_FALSE(fs::exists(work / "out"));
}

TEST_F(RunFolder, AStudyWithAPathForANameOrTooManyCasesIsRefusedBeforeAnythingIsWritten) {
  write("base.toml", read_all(kReference));
  write("named.toml", "name = \"../study\"\nbase = \"base.toml\"\n[matrix]\n\"particles.count\" = [100, 200]\n");
  expect_one_line(run("study named.toml"), "name");
  std::string values = "[";
  for (int i = 0; i < 11; ++i) values += std::to_string(100 + i) + (i < 10 ? ", " : "]");
  write("big.toml", "name = \"big\"\nbase = \"base.toml\"\n[matrix]\n\"particles.count\" = " + values +
                        "\n\"material.friction\" = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1]\n"
                        "\"material.restitution\" = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99]\n");
  expect_one_line(run("study big.toml"), "expands to more than 1000 cases");
  EXPECT_FALSE(fs::exists(work / "out"));
  EXPECT_FALSE(fs::exists(work / "study"));
}

TEST_F(RunFolder, AStudyOfManyCasesSaysHowFarItGotWritingThem) {
  write("base.toml", read_all(kReference));
  std::string counts = "[", seeds = "[";
  for (int i = 0; i < 12; ++i) counts += std::to_string(100 + i) + (i < 11 ? ", " : "]");
  for (int i = 0; i < 10; ++i) seeds += std::to_string(1 + i) + (i < 9 ? ", " : "]");
  write("many.toml", "name = \"many\"\nbase = \"base.toml\"\n[matrix]\n\"particles.count\" = " + counts +
                         "\n\"particles.seed\" = " + seeds + "\n");
  const std::string out = (top / "stdout.txt").string();
  const std::string cmd = "cd '" + work.string() + "' && " + kExe + " study many.toml --dry-run > " + out + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_all(out);
  const std::string text = read_all(out);
  EXPECT_NE(text.find("writing the study's case files: 12 of 120"), std::string::npos) << text.substr(0, 2000);
  EXPECT_NE(text.find("writing the study's case files: 120 of 120"), std::string::npos) << text.substr(0, 2000);
  EXPECT_EQ(std::distance(fs::directory_iterator(work / "out" / "many" / "cases"), fs::directory_iterator{}), 120);
}

TEST_F(RunFolder, ThreadsFarBeyondTheCoresAreRefusedBeforeAnythingIsWritten) {
  const int cores = usable_cores();
  const std::string too_many = std::to_string(4 * cores + 1);
  write("case.toml", read_all(kReference));
  expect_one_line(run("run case.toml -q --threads 4096"), "more than 4 threads per core");
  expect_one_line(run("run case.toml -q --threads " + too_many), "--threads " + too_many);
  expect_one_line(run("run case.toml -q", "OMP_NUM_THREADS=4096"), "OMP_NUM_THREADS=4096: more than 4 threads");
  expect_one_line(run("bench -n 2000 -s 1 --threads 4096"), "more than 4 threads per core");
  write("study.toml", "name = \"s\"\nthreads = 4096\ncases = [\"case.toml\"]\n");
  expect_one_line(run("study study.toml"), "threads = 4096: more than 4 threads per core");
  EXPECT_FALSE(fs::exists(work / "out"));
}

TEST_F(RunFolder, ACaseThatCannotFitInMemoryIsRefusedWithBothFigures) {
  // 200 000 beads (1500 B each) on a machine of 100 MB (the figure injected for the test).
  const std::string env = "BLENDEM_TEST_MEMORY_BYTES=100000000";
  const std::string text = edited("count = 500", "count = 200000");
  write("case.toml", text);
  Outcome o = run("check case.toml", env);
  expect_one_line(o, "the case needs about 300 MB (200000 beads 300 MB");
  EXPECT_NE(o.err.find("this machine has 100 MB"), std::string::npos) << o.err;
  expect_one_line(run("run case.toml -q", env), "the case needs about 300 MB");
  EXPECT_FALSE(fs::exists(work / "out"));
  // The same case where it fits is only described.
  write("small.toml", read_all(kReference));
  const std::string out = (top / "check.txt").string();
  EXPECT_EQ(std::system(("cd '" + work.string() + "' && " + env + " " + kExe + " check small.toml > " + out).c_str()),
            0);
  EXPECT_NE(read_all(out).find("memory             about 0.774 MB at the peak (beads 0.75 MB"), std::string::npos) << read_all(out);
  EXPECT_NE(read_all(out).find("this machine has 100 MB"), std::string::npos) << read_all(out);
}

TEST_F(RunFolder, APlacementRegionOfBillionsOfSitesIsRefusedBeforeItIsBuilt) {
  // One bead, a 2 m region: the whole lattice would be 10⁹ sites.
  std::string text = edited("count = 500", "count = 1");
  text.replace(text.find("region_min = [0.001, 0.001, 0.001]"), 34, "region_min = [-1, -1, -1]");
  text.replace(text.find("region_max = [0.019, 0.03, 0.019]"), 33, "region_max = [1, 1, 1]");
  expect_refused(text, "lattice sites; at most 200000000 are searched");
  // A region of 10⁴⁰ m a side (found by the case parser's fuzzer) overflowed the count.
  text = edited("count = 500", "count = 1");
  text.replace(text.find("region_min = [0.001, 0.001, 0.001]"), 34, "region_min = [-1e40, -1e40, -1e40]");
  text.replace(text.find("region_max = [0.019, 0.03, 0.019]"), 33, "region_max = [1e40, 1e40, 1e40]");
  expect_refused(text, "holds more than 10^19 lattice sites; at most 200000000 are searched");
}

// A run of the reference case that stops itself (SIGSTOP) once it has stepped
// to `step`, in `out`; returns its pid, the process stopped.
pid_t start_stopped_run(const fs::path& work, const std::string& args, std::uint64_t step) {
  return start_until_stopped("cd '" + work.string() + "' && BLENDEM_TEST_RAISE_AT_STEP=" + std::to_string(step) +
                             ":" + std::to_string(SIGSTOP) + " exec " + kExe + " " + args + " >/dev/null 2>&1");
}

TEST_F(RunFolder, ARunStillWritingItsFolderKeepsItAgainstForceAndResume) {
  write("case.toml", read_all(kReference));
  const pid_t first = start_stopped_run(work, "run case.toml -q --out held", 200);
  ASSERT_GT(first, 0);
  const std::string series = read_all(work / "held" / "series.csv"), log = read_all(work / "held" / "run.log");
  ASSERT_FALSE(series.empty()) << "the series is written row by row";
  const std::string who = "in use by blendem process " + std::to_string(first);
  expect_one_line(run("run case.toml -q --force --out held"), who);
  expect_one_line(run("run -q --resume held"), who);
  expect_one_line(run("run case.toml -q --out held"), who);
  EXPECT_EQ(read_all(work / "held" / "series.csv"), series);
  // Each line of the log is on disk as it is logged: the stopped run's says it started.
  EXPECT_NE(log.find("starting case 'reference'"), std::string::npos) << log;
  ::kill(first, SIGCONT);
  int status = 0;
  ::waitpid(first, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // Done, the folder is free again.
  EXPECT_EQ(run("run case.toml -q --force --out held").code, 0);
}

TEST_F(RunFolder, AKilledRunLeavesNoStaleLockAndALogOfHowFarItGot) {
  write("case.toml", read_all(kReference));
  const pid_t first = start_stopped_run(work, "run case.toml -q --out killed", 200);
  ASSERT_GT(first, 0);
  ::kill(first, SIGKILL);
  ::waitpid(first, nullptr, 0);
  EXPECT_NE(read_all(work / "killed" / "run.log").find("starting case 'reference'"), std::string::npos);
  const Outcome o = run("run case.toml -q --force --out killed");
  EXPECT_EQ(o.code, 0) << o.err;
}

TEST_F(RunFolder, AFolderLockedByAnotherProcessIsRefusedWithItsPid) {
  // This test's process holds the lock, as a run would.
  fs::create_directories(work / "mine");
  const int fd = ::open((work / "mine" / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = std::to_string(::getpid()) + "\n";
  ASSERT_EQ(::write(fd, pid.data(), pid.size()), static_cast<ssize_t>(pid.size()));
  write("case.toml", read_all(kReference));
  const std::string who = "in use by blendem process " + std::to_string(::getpid());
  expect_one_line(run("run case.toml -q --out mine"), who);
  write("study.toml", "name = \"s\"\ncases = [\"case.toml\"]\n");
  expect_one_line(run("study study.toml --out mine"), who);
  EXPECT_EQ(std::distance(fs::directory_iterator(work / "mine"), fs::directory_iterator{}), 1) << "wrote into it";
  ::close(fd);
  EXPECT_EQ(run("run case.toml -q --out mine").code, 0) << "a lock file alone is an empty folder";
}

TEST_F(RunFolder, ForceReplacesTheEarlierRunsOutputsSoThatTheNewRunResumesOnItsOwn) {
  // An earlier run with snapshots every 2 ms, then a new one with --force every 5 ms.
  write("dense.toml", edited("snapshot_interval = \"5 ms\"", "snapshot_interval = \"2 ms\""));
  ASSERT_EQ(run("run dense.toml -q --out f").code, 0);
  ASSERT_TRUE(fs::exists(work / "f" / "snapshots" / "snapshot_000000200.bin"));
  write("case.toml", read_all(kReference));
  ASSERT_EQ(run("run case.toml -q --force --stop-at-step 600 --out f").code, 3);
  EXPECT_FALSE(fs::exists(work / "f" / "snapshots" / "snapshot_000000200.bin")) << "an earlier run's snapshot";
  EXPECT_FALSE(fs::exists(work / "f" / "summary.json") && read_all(work / "f" / "summary.json").find("finished") !=
                                                               std::string::npos)
      << "the earlier run's summary";
  const Outcome o = run("run -q --resume f");
  EXPECT_EQ(o.code, 0) << o.err;
}

TEST_F(RunFolder, TheHintsSayOnlyWhatCanBeDone) {
  write("case.toml", read_all(kReference));
  fs::create_directories(work / "used");
  std::ofstream(work / "used" / "summary.json") << "{}";
  Outcome o = run("run case.toml -q --out used");
  expect_one_line(o, "--force");
  EXPECT_EQ(o.err.find("--resume"), std::string::npos) << "nothing to resume: " << o.err;
  std::ofstream(work / "used" / "checkpoint.bin") << "x";
  o = run("run case.toml -q --out used");
  expect_one_line(o, "or --resume to continue its run");
  // A disk that is full before the first checkpoint: nothing is kept, and the log says so.
  o = run("run case.toml -q --out full", "BLENDEM_TEST_DISK_BYTES=100");
  EXPECT_EQ(o.code, 1) << o.err;
  const std::string log = read_all(work / "full" / "run.log");
  EXPECT_NE(log.find("no checkpoint was written yet"), std::string::npos) << log;
  EXPECT_EQ(log.find("last good checkpoint"), std::string::npos) << log;
}

}  // namespace

// Exact restart through the command line: a run stopped and resumed, or
// killed at five steps and resumed each time, ends bitwise where the
// uninterrupted run ends; a checkpoint that fails to write (full disk) leaves
// the previous one loadable. The runs are stopped and killed at steps
// (--stop-at-step, BLENDEM_TEST_RAISE_AT_STEP), never at moments of the
// clock, so that a busy machine runs the same test.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kExe = BLENDEM_EXE;
const std::string kReference = BLENDEM_SOURCE_DIR "/cases/reference.toml";

std::string last_stderr;  // of the last run()

int run(const std::string& args, const std::string& env = "") {
  const std::string errfile =
      (fs::temp_directory_path() / ("blendem_restart_stderr_" + std::to_string(::getpid()) + ".txt")).string();
  const std::string cmd = env + " " + kExe + " " + args + " >/dev/null 2>" + errfile;
  const int status = std::system(cmd.c_str());
  std::ifstream in(errfile);
  last_stderr.assign(std::istreambuf_iterator<char>(in), {});
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs blendem with `args`, raising `signal` in it once it has stepped to
// `step` (BLENDEM_TEST_RAISE_AT_STEP); returns the wait status.
int run_until(const std::string& args, std::uint64_t step, int signal) {
  const std::string cmd = "BLENDEM_TEST_RAISE_AT_STEP=" + std::to_string(step) + ":" + std::to_string(signal) +
                          " exec " + kExe + " " + args + " >/dev/null 2>/dev/null";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// A refusal is one line that names the checkpoint and the problem.
void expect_refusal(int code, const std::string& needle) {
  EXPECT_EQ(code, 2) << last_stderr;
  EXPECT_NE(last_stderr.find(needle), std::string::npos) << last_stderr;
  EXPECT_EQ(last_stderr.find('\n'), last_stderr.size() - 1) << "not one line: " << last_stderr;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class Restart : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("blendem_restart_" + std::to_string(::getpid()));
  fs::path case_file = dir / "case.toml";
  void SetUp() override {
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::string text = read_all(kReference);
    auto set = [&](const std::string& from, const std::string& to) {
      const auto at = text.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    };
    set("duration = \"0.01 s\"", "duration = \"0.06 s\"");
    set("checkpoint_interval = \"10 min\"", "checkpoint_interval = \"0.01 s\"");
    set("interval = \"0.1 s\"", "interval = \"0.005 s\"");  // mixing.csv rows to compare
    std::ofstream(case_file) << text;
    ASSERT_EQ(run("run " + case_file.string() + " -q --out " + (dir / "straight").string()), 0);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir);
  }
  void expect_same_end(const fs::path& out) {
    const std::string a = read_all(dir / "straight" / "checkpoint.bin"), b = read_all(out / "checkpoint.bin");
    ASSERT_FALSE(a.empty());
    EXPECT_TRUE(a == b) << "final checkpoints differ";
    EXPECT_EQ(read_all(dir / "straight" / "series.csv"), read_all(out / "series.csv"));
    EXPECT_EQ(read_all(dir / "straight" / "mixing.csv"), read_all(out / "mixing.csv"));
    EXPECT_GT(read_all(out / "mixing.csv").size(), 1000u);
    const std::string last = "snapshots/snapshot_000006000.bin";
    EXPECT_EQ(read_all(dir / "straight" / last), read_all(out / last));
  }
};

TEST_F(Restart, StopAndResumeHalfwayIsBitwiseIdentical) {
  const fs::path out = dir / "stopped";
  ASSERT_EQ(run("run " + case_file.string() + " -q --stop-at-step 2000 --out " + out.string()), 3);
  ASSERT_EQ(run("run -q --resume " + out.string()), 0);
  expect_same_end(out);
}

TEST_F(Restart, ResumeOnOtherThreadCountIsBitwiseIdentical) {
  const fs::path out = dir / "threads";
  ASSERT_EQ(run("run " + case_file.string() + " -q --threads 1 --stop-at-step 1500 --out " + out.string()), 3);
  ASSERT_EQ(run("run -q --threads 2 --resume " + out.string()), 0);
  expect_same_end(out);
}

TEST_F(Restart, KilledAtFiveStepsAndResumedIsBitwiseIdentical) {
  const fs::path out = dir / "killed";
  // SIGKILL at five steps of the 6000, drawn once: each attempt resumes from
  // the last checkpoint (the first is written by --stop-at-step; more follow
  // every 10 ms of wall time, however many the machine's speed makes) and dies
  // after that step's outputs and before its checkpoint, so that the outputs
  // run ahead of the checkpoint it leaves. Whatever checkpoints the attempts
  // wrote, the end must be bitwise the straight run's.
  ASSERT_EQ(run("run " + case_file.string() + " -q --stop-at-step 100 --out " + out.string()), 3);
  std::mt19937 rng(2026);
  std::uniform_int_distribution<std::uint64_t> offset(100, 1100);
  std::uint64_t at = 100;
  for (int kill = 0; kill < 5; ++kill) {
    at += offset(rng);
    const int status = run_until("run -q --resume " + out.string(), at, SIGKILL);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "attempt " << kill << " at step " << at;
  }
  ASSERT_EQ(run("run -q --resume " + out.string()), 0);
  expect_same_end(out);
}

TEST_F(Restart, SigtermAndSigintWriteACheckpointAndExitWithCodeThree) {
  for (int sig : {SIGTERM, SIGINT}) {
    const fs::path out = dir / ("signal" + std::to_string(sig));
    const int status = run_until("run -q --out " + out.string() + " " + case_file.string(), 2000, sig);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
    EXPECT_EQ(WEXITSTATUS(status), 3);
    EXPECT_NE(read_all(out / "run.log").find("checkpoint written"), std::string::npos);
    ASSERT_EQ(run("run -q --resume " + out.string()), 0);
    expect_same_end(out);
  }
}

TEST_F(Restart, FullDiskDuringCheckpointStopsClearlyAndKeepsThePreviousOne) {
  const fs::path out = dir / "full";
  ASSERT_EQ(run("run " + case_file.string() + " -q --stop-at-step 1000 --out " + out.string()), 3);
  const std::string good = read_all(out / "checkpoint.bin");
  // The next checkpoint runs out of space half way.
  const int code = run("run -q --resume " + out.string(), "BLENDEM_TEST_DISK_BYTES=" + std::to_string(good.size() / 2));
  EXPECT_EQ(code, 1);
  EXPECT_NE(read_all(out / "run.log").find("no space left"), std::string::npos);
  EXPECT_EQ(read_all(out / "checkpoint.bin"), good) << "the previous checkpoint was damaged";
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_NE(entry.path().extension(), ".partial") << "left a partial file: " << entry.path();
  ASSERT_EQ(run("run -q --resume " + out.string()), 0);
  expect_same_end(out);
}

TEST_F(Restart, RefusesACheckpointOfAnotherCaseOrAGarbledOne) {
  const fs::path out = dir / "other";
  ASSERT_EQ(run("run " + case_file.string() + " -q --stop-at-step 500 --out " + out.string()), 3);
  const std::string ckpt = read_all(out / "checkpoint.bin");
  std::ofstream(out / "case.toml", std::ios::app) << "\n# edited\n";
  expect_refusal(run("run -q --resume " + out.string()), "another case");
  std::ofstream(out / "case.toml") << read_all(case_file);
  std::ofstream(out / "checkpoint.bin", std::ios::binary) << ckpt.substr(0, ckpt.size() / 3);
  expect_refusal(run("run -q --resume " + out.string()), "truncated");
  std::string flipped = ckpt;
  flipped[flipped.size() / 2] ^= 0x5a;
  std::ofstream(out / "checkpoint.bin", std::ios::binary) << flipped;
  expect_refusal(run("run -q --resume " + out.string()), "checksum");
  std::string other_version = ckpt;
  other_version[8] = 9;
  std::ofstream(out / "checkpoint.bin", std::ios::binary) << other_version;
  expect_refusal(run("run -q --resume " + out.string()), "format version 9");
  expect_refusal(run("run -q --resume " + (dir / "nowhere").string()), "not a blendem run folder");
}

// A resume continues the folder it is in: the checkpoint records what the
// folder's outputs held when it was written, and a folder that does not hold
// that is refused with the reason, before anything in it is touched.
TEST_F(Restart, ALaterCheckpointOfTheSameCaseCopiedInIsRefused) {
  const fs::path early = dir / "early", late = dir / "late";
  ASSERT_EQ(run("run " + case_file.string() + " -q --stop-at-step 500 --out " + early.string()), 3);
  ASSERT_EQ(run("run " + case_file.string() + " -q --stop-at-step 1600 --out " + late.string()), 3);
  const std::string series = read_all(early / "series.csv"), own = read_all(early / "checkpoint.bin");
  fs::copy_file(late / "checkpoint.bin", early / "checkpoint.bin", fs::copy_options::overwrite_existing);
  expect_refusal(run("run -q --resume " + early.string()), "series.csv holds");
  EXPECT_NE(last_stderr.find("(case 'reference', step 1600"), std::string::npos) << last_stderr;
  EXPECT_NE(last_stderr.find("came from another run"), std::string::npos) << last_stderr;
  EXPECT_EQ(read_all(early / "series.csv"), series) << "the refused resume changed the series";
  // Its own checkpoint back: it continues, and ends as the straight run.
  std::ofstream(early / "checkpoint.bin", std::ios::binary) << own;
  ASSERT_EQ(run("run -q --resume " + early.string()), 0) << last_stderr;
  expect_same_end(early);
}

TEST_F(Restart, AnotherCasesCaseAndCheckpointSwappedInAreRefusedByTheCasesName) {
  std::string text = read_all(case_file);
  text.replace(text.find("name = \"reference\""), 18, "name = \"other\"");
  text.replace(text.find("friction = 0.3"), 14, "friction = 0.5");
  const fs::path other_case = dir / "other.toml";
  std::ofstream(other_case) << text;
  const fs::path mine = dir / "mine", other = dir / "other";
  // Stopped after the first contacts (at 7 ms), where the two runs' series differ.
  ASSERT_EQ(run("run " + case_file.string() + " -q --stop-at-step 1500 --out " + mine.string()), 3);
  ASSERT_EQ(run("run " + other_case.string() + " -q --stop-at-step 1500 --out " + other.string()), 3);
  const std::string series = read_all(mine / "series.csv");
  // Its checkpoint alone: refused as another case's, by name.
  fs::copy_file(other / "checkpoint.bin", mine / "checkpoint.bin", fs::copy_options::overwrite_existing);
  expect_refusal(run("run -q --resume " + mine.string()), "the checkpoint is of case 'other'");
  EXPECT_NE(last_stderr.find("the case.toml beside it is of case 'reference'"), std::string::npos) << last_stderr;
  // Its case.toml too: the case and the checkpoint agree, the folder's outputs do not.
  fs::copy_file(other / "case.toml", mine / "case.toml", fs::copy_options::overwrite_existing);
  expect_refusal(run("run -q --resume " + mine.string()), "(case 'other', step 1500");
  EXPECT_NE(last_stderr.find("came from another run"), std::string::npos) << last_stderr;
  EXPECT_EQ(read_all(mine / "series.csv"), series) << "the refused resume changed the series";
}

TEST_F(Restart, AFolderWhoseLabelsOrSnapshotsAreAnotherRunsIsRefused) {
  const fs::path out = dir / "labels";
  ASSERT_EQ(run("run " + case_file.string() + " -q --stop-at-step 500 --out " + out.string()), 3);
  std::string labels = read_all(out / "labels.bin");
  labels[labels.size() - 1] ^= 1;
  std::ofstream(out / "labels.bin", std::ios::binary) << labels;
  expect_refusal(run("run -q --resume " + out.string()), "labels.bin is not the one of the run");
  labels[labels.size() - 1] ^= 1;
  std::ofstream(out / "labels.bin", std::ios::binary) << labels;
  fs::remove(out / "snapshots" / "snapshot_000000000.bin");
  expect_refusal(run("run -q --resume " + out.string()), "snapshots/ holds 1 snapshot files up to the checkpoint's step, and the run that wrote checkpoint.bin (case 'reference', step 500, t = 0.005 s) had written 2");
}

TEST_F(Restart, ACaseNamedAfterItsFileKeepsItsNameWhenResumed) {
  std::string text = read_all(case_file);
  text.replace(text.find("name = \"reference\""), 18, "# no name");
  const fs::path file = dir / "named_by_file.toml";
  std::ofstream(file) << text;
  const fs::path out = dir / "by_file";
  ASSERT_EQ(run("run " + file.string() + " -q --stop-at-step 300 --out " + out.string()), 3);
  ASSERT_EQ(run("run -q --resume " + out.string()), 0) << last_stderr;
  EXPECT_NE(read_all(out / "summary.json").find("\"case\": \"named_by_file\""), std::string::npos)
      << read_all(out / "summary.json");
}

}  // namespace

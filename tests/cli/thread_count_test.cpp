// More threads than cores make a run slower, not faster (every phase waits on
// the threads that share a core), so `run` says so on stderr; with threads
// within the cores it says nothing. Another process on the run's cores slows
// it as much, and the run says so too, from the CPU time it got.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "stopped_process.hpp"

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int code = -1;
  std::string err, summary;
};

// The first CPU this process may run on.
int first_cpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 0;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) return c;
  return 0;
}

// A process that keeps CPU `cpu` busy until it is killed (or for 60 s).
pid_t start_busy_process(int cpu) {
  const pid_t pid = fork();
  if (pid == 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    sched_setaffinity(0, sizeof set, &set);
    alarm(60);
    for (;;) asm volatile("" ::: "memory");
  }
  return pid;
}

std::string summary_number(const std::string& summary, const std::string& key) {
  const std::size_t at = summary.find("\"" + key + "\":");
  return at == std::string::npos ? "" : summary.substr(at + key.size() + 3, 12);
}

// `prefix` goes before the command (e.g. taskset).
Outcome run_fixed_case(int threads, const std::string& prefix = "") {
  const fs::path dir = fs::temp_directory_path() / ("blendem_threads_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string err = (dir / "stderr.txt").string();
  const std::string cmd = prefix + std::string(BLENDEM_EXE) + " run " + BLENDEM_SOURCE_DIR +
                          "/tests/regression/fixed_case.toml --quiet --force --out " + (dir / "out").string() +
                          " --threads " + std::to_string(threads) + " >/dev/null 2>" + err;
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  o.err.assign(std::istreambuf_iterator<char>(in), {});
  std::ifstream summary(dir / "out" / "summary.json");
  o.summary.assign(std::istreambuf_iterator<char>(summary), {});
  fs::remove_all(dir);
  return o;
}

TEST(ThreadCount, MoreThreadsThanCoresIsWarnedOf) {
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  ASSERT_GT(cores, 0);
  const Outcome o = run_fixed_case(cores + 1);
  EXPECT_EQ(o.code, 0) << o.err;
  // The cores counted are those this process may use (its affinity), at most `cores`.
  const std::string expected = "warning: " + std::to_string(cores + 1) + " threads on ";
  EXPECT_NE(o.err.find(expected), std::string::npos) << o.err;
}

TEST(ThreadCount, OneThreadIsNotWarnedOf) {
  const Outcome o = run_fixed_case(1);
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.err.find(" threads on "), std::string::npos) << o.err;
  // The share it got is measured and recorded; what it is depends on what
  // else the machine runs (a busy CI machine may warn of it), so only its
  // range is checked here.
  const double share = std::stod(summary_number(o.summary, "core_share"));
  EXPECT_GT(share, 0.0) << o.summary;
  EXPECT_LT(share, 1.1) << o.summary;
}

TEST(ThreadCount, ARunThatSharesItsCoreWithAnotherProcessSaysSo) {
  const int cpu = first_cpu();
  const pid_t busy = start_busy_process(cpu);
  ASSERT_GT(busy, 0);
  const Outcome o = run_fixed_case(1, "taskset -c " + std::to_string(cpu) + " ");
  kill(busy, SIGKILL);
  waitpid(busy, nullptr, 0);
  EXPECT_EQ(o.code, 0) << o.err;
  // Two processes on one core: about half each.
  EXPECT_NE(o.err.find("the run's 1 thread got "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("% of its core's time: other processes"), std::string::npos) << o.err;
  EXPECT_LT(std::stod(summary_number(o.summary, "core_share")), 0.75) << o.summary;
}

TEST(ThreadCount, ARunThatWasPausedSaysSoAndNotThatItSharedItsCores) {
  // The run stops itself (SIGSTOP) inside a stretch of stepping at step 100;
  // the test lets it stand stopped for 2 s and continues it. Its threads then
  // neither ran nor waited for a core: a pause, whatever else the machine runs.
  const fs::path dir = fs::temp_directory_path() / ("blendem_paused_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string err = (dir / "stderr.txt").string();
  const std::string cmd = "BLENDEM_TEST_RAISE_AT_STEP=100:" + std::to_string(SIGSTOP) + ":stepping exec " +
                          std::string(BLENDEM_EXE) + " run " + BLENDEM_SOURCE_DIR +
                          "/tests/regression/fixed_case.toml --quiet --out " + (dir / "out").string() +
                          " --threads 1 >/dev/null 2>" + err;
  const pid_t pid = start_until_stopped(cmd);
  ASSERT_GT(pid, 0);
  int status = 0;
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ::kill(pid, SIGCONT);
  ::waitpid(pid, &status, 0);
  std::ifstream in(err);
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  fs::remove_all(dir);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
  EXPECT_NE(text.find("the process was paused"), std::string::npos) << text;
  EXPECT_EQ(text.find("other processes (in a virtual machine"), std::string::npos) << text;
}

}  // namespace

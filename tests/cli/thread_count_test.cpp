// More threads than cores make a run slower, not faster (every phase waits on
// the threads that share a core), so `run` says so on stderr; with threads
// within the cores it says nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int code = -1;
  std::string err;
};

Outcome run_fixed_case(int threads) {
  const fs::path dir = fs::temp_directory_path() / ("blendem_threads_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string err = (dir / "stderr.txt").string();
  const std::string cmd = std::string(BLENDEM_EXE) + " run " + BLENDEM_SOURCE_DIR +
                          "/tests/regression/fixed_case.toml --quiet --force --out " + (dir / "out").string() +
                          " --threads " + std::to_string(threads) + " >/dev/null 2>" + err;
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  o.err.assign(std::istreambuf_iterator<char>(in), {});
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
  EXPECT_EQ(o.err.find("warning"), std::string::npos) << o.err;
}

}  // namespace

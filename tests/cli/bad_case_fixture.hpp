#pragma once
// The fixture of the bad-input tests: a case written to a temporary folder
// and checked through the real command line, with what it printed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace bad_input {

namespace fs = std::filesystem;

inline const std::string kExe = BLENDEM_EXE;
inline const std::string kReference = BLENDEM_SOURCE_DIR "/cases/reference.toml";

struct Outcome {
  int code = -1;
  std::string err;
};

inline Outcome run(const std::string& args) {
  const std::string errfile = (fs::temp_directory_path() / ("blendem_cli_stderr_" + std::to_string(::getpid()) + ".txt")).string();
  const std::string cmd = kExe + " " + args + " >/dev/null 2>" + errfile;
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(errfile);
  o.err.assign(std::istreambuf_iterator<char>(in), {});
  return o;
}

inline std::string reference_text() {
  std::ifstream in(kReference);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The reference case with the first occurrence of `from` replaced by `to`.
inline std::string edited(const std::string& from, const std::string& to) {
  std::string text = reference_text();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class BadCase : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("blendem_bad_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  // Writes `text` as a case and runs `blendem check` on it.
  Outcome check(const std::string& text, const std::string& name = "case.toml") {
    const fs::path file = dir / name;
    std::ofstream(file, std::ios::binary) << text;
    return run("check " + file.string());
  }
  void expect_one_line_error(const Outcome& o, const std::string& needle) {
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << o.err;
    ASSERT_FALSE(o.err.empty());
    EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << "not one line: " << o.err;
  }
  // file:line: key: — the message names where the problem is.
  void expect_located(const Outcome& o, const std::string& key) {
    expect_one_line_error(o, key);
    EXPECT_TRUE(std::regex_search(o.err, std::regex("case\\.toml:[0-9]+: " + std::regex_replace(key, std::regex("[\\[\\].]"), "\\$&"))))
        << o.err;
  }
};

}  // namespace bad_input

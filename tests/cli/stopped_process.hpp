#pragma once
// A command started through the shell that stops itself (SIGSTOP, by the
// test hook BLENDEM_TEST_RAISE_AT_STEP in the command's environment): the
// caller gets its pid once it has stopped, or -1 when it ended first.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

inline pid_t start_until_stopped(const std::string& shell_command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", shell_command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, WUNTRACED);
  EXPECT_TRUE(WIFSTOPPED(status)) << "ended before it stopped itself: " << shell_command;
  return WIFSTOPPED(status) ? pid : -1;
}

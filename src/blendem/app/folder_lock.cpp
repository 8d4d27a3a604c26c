#include "blendem/app/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "blendem/core/input_error.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

// The folders this process holds, by their canonical path, and the open lock
// files: never closed, so the locks last as long as the process.
std::map<std::string, int>& held() {
  static std::map<std::string, int> folders;
  return folders;
}

std::string holder_of(int fd) {
  char text[32] = {};
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  int pid = 0;
  if (n > 0 && std::sscanf(text, "%d", &pid) == 1 && pid > 0) return "blendem process " + std::to_string(pid);
  return "another process";
}

void lock(const std::string& dir, bool create) {
  std::error_code ec;
  const std::string key = fs::weakly_canonical(dir, ec).string();
  if (held().count(key)) return;
  const std::string file = (fs::path(dir) / kLockFileName).string();
  const int fd = open(file.c_str(), O_RDWR | O_CLOEXEC | (create ? O_CREAT : 0), 0644);
  if (fd < 0) {
    if (!create && errno == ENOENT) return;
    throw InputError(file + ": cannot open the folder's lock file: " + std::strerror(errno));
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string who = holder_of(fd);
    close(fd);
    if (error == EWOULDBLOCK)
      throw InputError(dir + ": the folder is in use by " + who +
                       " (one run writes a folder at a time; wait for it, stop it, or give another --out)");
    throw InputError(file + ": cannot lock the folder: " + std::strerror(error));
  }
  const std::string pid = std::to_string(getpid()) + "\n";
  // Without the pid the lock still holds; a refused process then names "another process".
  [[maybe_unused]] const bool named =
      ftruncate(fd, 0) == 0 && pwrite(fd, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size());
  held()[key] = fd;
}

}  // namespace

void lock_folder(const std::string& dir) { lock(dir, true); }
void lock_folder_if_locked(const std::string& dir) { lock(dir, false); }

}  // namespace blendem

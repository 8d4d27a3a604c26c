#include "blendem/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace blendem {
namespace {

// For the tests of a full disk: BLENDEM_TEST_DISK_BYTES=N lets the process
// write N bytes in all through this function, after which writes fail as on a
// full file system (the file is cut short where the space ran out).
std::atomic<long long>& disk_budget() {
  static std::atomic<long long> budget = [] {
    const char* v = std::getenv("BLENDEM_TEST_DISK_BYTES");
    return v ? std::atoll(v) : -1LL;
  }();
  return budget;
}

bool consume_disk_budget(const std::string& temp) {
  std::atomic<long long>& budget = disk_budget();
  if (budget.load() < 0) return true;
  std::error_code ec;
  const auto size = static_cast<long long>(std::filesystem::file_size(temp, ec));
  const long long left = budget.fetch_sub(size);
  if (left >= size) return true;
  std::filesystem::resize_file(temp, static_cast<std::uintmax_t>(std::max(0LL, left)), ec);
  return false;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write, bool binary) {
  const std::string temp = path + ".partial";
  {
    std::ofstream out(temp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    write(out);
    out.flush();
    if (!out) {
      std::remove(temp.c_str());
      throw std::runtime_error(path + ": write failed (disk full?)");
    }
  }
  if (!consume_disk_budget(temp)) {
    std::remove(temp.c_str());
    throw std::runtime_error(path + ": write failed: no space left on the device");
  }
  const int fd = ::open(temp.c_str(), O_RDONLY);
  if (fd >= 0) {
    const bool synced = ::fsync(fd) == 0;
    ::close(fd);
    if (!synced) {
      std::remove(temp.c_str());
      throw std::runtime_error(path + ": fsync failed: " + std::strerror(errno));
    }
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    std::remove(temp.c_str());
    throw std::runtime_error(path + ": cannot rename into place: " + std::strerror(errno));
  }
  // The rename lives in the folder: sync it too, so that a power cut cannot
  // bring back the old name.
  const std::string folder = std::filesystem::path(path).parent_path().string();
  const int dir_fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace blendem

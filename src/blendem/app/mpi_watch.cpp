#include "blendem/app/mpi_watch.hpp"

#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "blendem/app/commands.hpp"

namespace blendem {
namespace {

struct Whereabouts {
  char host[64] = {};
  int pid = 0;
};

// Gone, or a zombie that its parent has not yet reaped.
bool ended(int pid) {
  if (kill(pid, 0) != 0) return errno == ESRCH;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const std::size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z';
}

}  // namespace

RankWatch::RankWatch(std::string resume_hint) : hint_(std::move(resume_hint)) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  Whereabouts mine;
  gethostname(mine.host, sizeof mine.host - 1);
  mine.pid = static_cast<int>(getpid());
  std::vector<Whereabouts> all(rank == 0 ? size : 0);
  MPI_Gather(&mine, sizeof mine, MPI_BYTE, all.data(), sizeof mine, MPI_BYTE, 0, MPI_COMM_WORLD);
  if (rank != 0) return;
  for (int q = 1; q < size; ++q)
    if (std::strncmp(all[q].host, mine.host, sizeof mine.host) == 0) ranks_.push_back(q), pids_.push_back(all[q].pid);
  if (ranks_.empty()) return;
  thread_ = std::thread([this] {
    while (!stop_.load()) {
      for (std::size_t k = 0; k < pids_.size(); ++k)
        if (ended(pids_[k]) && !stop_.load()) {
          std::fprintf(stderr,
                       "blendem: error: rank %d (process %d) ended before the run did (killed, or out of memory?); "
                       "the job stops, and the run folder's last checkpoint resumes it: %s\n",
                       ranks_[k], pids_[k], hint_.c_str());
          std::fflush(stderr);
          _exit(kExitFailure);
        }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
}

void RankWatch::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

RankWatch::~RankWatch() { stop(); }

}  // namespace blendem

#pragma once
// Rank 0's watch over the other ranks on its own node (issue 29; built with
// MPI only). A rank that dies (killed, out of memory) leaves the others
// blocked in MPI until mpirun kills them, and mpirun's own notice says only
// which process it was. The watch says in one line which rank ended and that
// the run folder's last checkpoint resumes the run, and ends the job. Ranks
// on other nodes are left to mpirun.
#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace blendem {

class RankWatch {
 public:
  // Collective over MPI_COMM_WORLD: each rank's node and process id to rank
  // 0, which starts watching those on its node. `resume_hint`: the command
  // that continues the run, for the message.
  explicit RankWatch(std::string resume_hint);
  ~RankWatch();
  RankWatch(const RankWatch&) = delete;
  RankWatch& operator=(const RankWatch&) = delete;
  // Stops watching: before the ranks are told to end.
  void stop();

 private:
  std::string hint_;
  std::vector<int> ranks_, pids_;  // the watched: their ranks and process ids
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace blendem

#pragma once
// The memory a case will need, estimated before any of it is spent, and the
// memory this machine (or its container) has: a case that cannot fit is
// refused at once rather than ending in std::bad_alloc minutes later.
#include <cstdint>
#include <string>

#include "blendem/io/case_file.hpp"

namespace blendem {

// Bytes a bead needs at the peak of a run: its state and list (478 at 10⁶
// beads, BENCHMARKS.md; `bench -n 1000000` peaks at 545 MB resident) and the
// buffer of a checkpoint being written (some 600 B a bead, up to twice that
// while the buffer grows).
inline constexpr double kPeakBytesPerBead = 1500;

struct MemoryEstimate {
  double beads = 0, cells = 0, grids = 0;  // bytes
  double total() const { return beads + cells + grids; }
};

MemoryEstimate estimate_memory(const Case& c);

// MemTotal, or the cgroup's memory.max where that is lower; 0 when unknown
// (BLENDEM_TEST_MEMORY_BYTES=N stands for it in the tests).
std::uint64_t machine_memory_bytes();

// "1.2 GB": bytes for a message.
std::string memory_text(double bytes);

// Throws InputError, with both figures, when the estimate exceeds the machine's memory.
void check_memory_fits(const Case& c);

}  // namespace blendem

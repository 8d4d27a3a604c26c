#include "blendem/app/memory_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "blendem/core/input_error.hpp"

namespace blendem {

MemoryEstimate estimate_memory(const Case& c) {
  const Model& model = c.model;
  MemoryEstimate e;
  e.beads = kPeakBytesPerBead * static_cast<double>(c.particles.count);
  // The cell grid over the domain (one offset per cell), cells as the step sizes them.
  const double cell = model.materials.materials.at(0).diameter + model.neighbor.skin;
  const Vec3 extent = model.domain_max - model.domain_min;
  const double cells = std::max(1.0, std::floor(extent.x / cell)) * std::max(1.0, std::floor(extent.y / cell)) *
                       std::max(1.0, std::floor(extent.z / cell));
  e.cells = 4 * cells;
  for (const auto& grid : model.grid_store) e.grids += static_cast<double>(grid->bytes());
  return e;
}

std::uint64_t machine_memory_bytes() {
  // For the tests: BLENDEM_TEST_MEMORY_BYTES=N stands for the machine's memory.
  if (const char* v = std::getenv("BLENDEM_TEST_MEMORY_BYTES")) return std::strtoull(v, nullptr, 10);
  std::uint64_t total = 0;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::uint64_t kb = 0;
  while (meminfo >> key >> kb) {
    if (key == "MemTotal:") {
      total = kb * 1024;
      break;
    }
    meminfo.ignore(256, '\n');
  }
  // A container's limit (cgroup v2), where there is one.
  std::ifstream limit("/sys/fs/cgroup/memory.max");
  std::uint64_t max = 0;
  if (limit >> max && max > 0) total = total ? std::min(total, max) : max;
  return total;
}

std::string memory_text(double bytes) {
  char text[32];
  if (bytes >= 1e9)
    std::snprintf(text, sizeof text, "%.3g GB", bytes / 1e9);
  else
    std::snprintf(text, sizeof text, "%.3g MB", bytes / 1e6);
  return text;
}

void check_memory_fits(const Case& c) {
  const MemoryEstimate e = estimate_memory(c);
  const std::uint64_t machine = machine_memory_bytes();
  if (machine == 0 || e.total() <= static_cast<double>(machine)) return;
  throw InputError(c.file + ": the case needs about " + memory_text(e.total()) + " (" +
                   std::to_string(c.particles.count) + " beads " + memory_text(e.beads) + ", cells " +
                   memory_text(e.cells) + ", SDF grids " + memory_text(e.grids) + ") and this machine has " +
                   memory_text(static_cast<double>(machine)) + ": fewer beads, a smaller domain or a coarser grid");
}

}  // namespace blendem

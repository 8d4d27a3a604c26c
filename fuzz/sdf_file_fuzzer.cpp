// libFuzzer target: any bytes as a baked SDF file (or a labels file) must be
// read into a grid whose every sample stays inside its arrays, or give an
// InputError, never a crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "blendem/core/input_error.hpp"
#include "blendem/io/checkpoint.hpp"
#include "blendem/io/labels_file.hpp"
#include "blendem/io/sdf_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/blendem_fuzz_sdf_" + std::to_string(::getpid()) + ".sdf";
  // Repair the trailing checksum (FNV-1a of everything after magic and
  // version), so that mutations reach the checks behind it.
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 12 + 8) {
    const std::uint64_t h = blendem::content_hash(bytes.data() + 12, bytes.size() - 20);
    std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
  }
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  try {
    const blendem::SdfGrid grid = blendem::read_sdf(path);
    const blendem::SdfGridView view = grid.view();
    // Corners and centre of the grid's box, and beyond it.
    const double span[3] = {grid.bricks[0] * grid.spacing * blendem::kBrickCells,
                            grid.bricks[1] * grid.spacing * blendem::kBrickCells,
                            grid.bricks[2] * grid.spacing * blendem::kBrickCells};
    for (double f : {-0.1, 0.0, 0.37, 0.5, 0.999, 1.2})
      blendem::sample_grid(view, grid.origin + blendem::Vec3{f * span[0], f * span[1], f * span[2]});
  } catch (const blendem::InputError&) {
  }
  try {
    blendem::read_labels(path);
  } catch (const blendem::InputError&) {
  }
  return 0;
}

// libFuzzer target: any bytes as an STL mesh must give a checked mesh or an
// InputError, never a crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "blendem/geometry/stl_reader.hpp"
#include "blendem/core/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/blendem_fuzz_mesh_" + std::to_string(::getpid()) + ".stl";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    blendem::load_wall_mesh(path, 1e-3, "mm");
  } catch (const blendem::InputError&) {
  }
  return 0;
}

// libFuzzer target: any bytes as a checkpoint or a snapshot must load or give
// an InputError, never a crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "blendem/io/case_error.hpp"
#include "blendem/io/checkpoint.hpp"
#include "blendem/io/snapshot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/blendem_fuzz_" + std::to_string(::getpid()) + ".bin";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    blendem::State state;
    // The fuzzer cannot know the case hash; take it from the header so that the
    // payload itself is what gets exercised.
    std::uint64_t case_hash = 0;
    if (size >= 24) std::memcpy(&case_hash, data + 16, 8);
    blendem::read_checkpoint(path, case_hash, state);
  } catch (const blendem::InputError&) {
  }
  try {
    blendem::read_snapshot(path);
  } catch (const blendem::InputError&) {
  }
  return 0;
}

// libFuzzer target: any bytes as a checkpoint or a snapshot must load or give
// an InputError, never a crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "blendem/core/input_error.hpp"
#include "blendem/io/checkpoint.hpp"
#include "blendem/io/snapshot.hpp"

namespace {
void write(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/blendem_fuzz_" + std::to_string(::getpid()) + ".bin";
  std::string bytes(reinterpret_cast<const char*>(data), size);
  // Half the inputs get a repaired header (payload size and checksum), so that
  // the mutations reach the payload's own checks instead of stopping at the
  // checksum; the other half exercise the header checks as they are.
  if (size >= 56 && (data[size - 1] & 1)) {
    const std::uint64_t payload_size = size - 56;
    const std::uint64_t hash = blendem::content_hash(bytes.data() + 56, payload_size);
    std::memcpy(bytes.data() + 40, &payload_size, 8);
    std::memcpy(bytes.data() + 48, &hash, 8);
  }
  write(path, bytes);
  try {
    blendem::State state;
    // The fuzzer cannot know the case hash; take it from the header so that the
    // payload itself is what gets exercised.
    std::uint64_t case_hash = 0;
    if (size >= 24) std::memcpy(&case_hash, data + 16, 8);
    blendem::read_checkpoint(path, case_hash, "", state);
  } catch (const blendem::InputError&) {
  }
  try {
    blendem::read_snapshot(path);
  } catch (const blendem::InputError&) {
  }
  return 0;
}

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
  // From version 2 a folder record of R bytes (R at offset 40) comes first,
  // and the payload's hash is seeded with the record's.
  std::uint32_t version = 0;
  if (size >= 12) std::memcpy(&version, data + 8, 4);
  std::uint64_t record = 0;
  if (version >= 2 && size >= 48) std::memcpy(&record, data + 40, 8);
  if (version < 2 && size >= 56 && (data[size - 1] & 1)) {
    const std::uint64_t payload_size = size - 56;
    const std::uint64_t hash = blendem::content_hash(bytes.data() + 56, payload_size);
    std::memcpy(bytes.data() + 40, &payload_size, 8);
    std::memcpy(bytes.data() + 48, &hash, 8);
  } else if (version >= 2 && record <= 4096 && size >= 64 + record && (data[size - 1] & 1)) {
    const std::uint64_t payload_size = size - 64 - record;
    const std::uint64_t seed = blendem::content_hash(bytes.data() + 48, record);
    const std::uint64_t hash = blendem::content_hash(bytes.data() + 64 + record, payload_size, seed);
    std::memcpy(bytes.data() + 48 + record, &payload_size, 8);
    std::memcpy(bytes.data() + 56 + record, &hash, 8);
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

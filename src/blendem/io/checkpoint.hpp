#pragma once
// Checkpoints: the complete State, so that a resumed run continues bitwise as
// if it had never stopped. Versioned binary format with a checksum, written
// atomically (docs/FORMATS.md). A checkpoint remembers the hash of the case
// text it belongs to and refuses another case or another format version.
#include <cstdint>
#include <string>

#include "blendem/integrate/state.hpp"

namespace blendem {

inline constexpr std::uint32_t kCheckpointVersion = 1;

// FNV-1a, 64 bit: identifies a case text and checks a checkpoint's payload.
std::uint64_t content_hash(const void* data, std::size_t size, std::uint64_t seed = 0xcbf29ce484222325ull);
std::uint64_t file_content_hash(const std::string& path);

void write_checkpoint(const std::string& path, const State& state, std::uint64_t case_hash);

// Reads a checkpoint into `state` (then call `resume` before stepping).
// Throws InputError naming the file for a missing, truncated, corrupt or
// foreign checkpoint.
void read_checkpoint(const std::string& path, std::uint64_t case_hash, State& state);

}  // namespace blendem

#pragma once
// Checkpoints: the complete State, so that a resumed run continues bitwise as
// if it had never stopped. Versioned binary format with a checksum, written
// atomically (docs/FORMATS.md). A checkpoint remembers the hash of the case
// text it belongs to and refuses another case or another format version.
#include <cstdint>
#include <optional>
#include <string>

#include "blendem/integrate/state.hpp"
#include "blendem/io/rows_digest.hpp"

namespace blendem {

// 2: the folder record; 3: the overlap guard's count (State::overlap_beyond_steps).
// Versions 1 and 2 are still read (without them).
inline constexpr std::uint32_t kCheckpointVersion = 4;  // 4: the history width and EPSD's rolling springs

// What the run folder held when the checkpoint was written: a resume checks
// the folder against it before it continues, so that a checkpoint copied in
// from another run, or another case's case.toml and checkpoint swapped in, is
// refused with the reason rather than continued on outputs of another run.
struct FolderRecord {
  std::string case_name;
  RowsDigest series, mixing, surface;  // of series.csv, mixing.csv, surface.csv (empty: not written)
  std::uint64_t labels = 0;            // content hash of labels.bin (0: none)
  std::uint64_t snapshots = 0;         // snapshot files at steps up to the checkpoint's
  bool operator==(const FolderRecord&) const = default;
};

// FNV-1a, 64 bit: identifies a case text and checks a checkpoint's payload.
std::uint64_t content_hash(const void* data, std::size_t size, std::uint64_t seed = 0xcbf29ce484222325ull);
std::uint64_t file_content_hash(const std::string& path);

void write_checkpoint(const std::string& path, const State& state, std::uint64_t case_hash,
                      const FolderRecord& record = {});

// Reads a checkpoint into `state` (then call `resume` before stepping) and
// returns its folder record (none in a version-1 checkpoint). Throws
// InputError naming the file for a missing, truncated, corrupt or foreign
// checkpoint; one of another case names that case (`case_name` is the
// folder's own).
std::optional<FolderRecord> read_checkpoint(const std::string& path, std::uint64_t case_hash,
                                            const std::string& case_name, State& state);

}  // namespace blendem

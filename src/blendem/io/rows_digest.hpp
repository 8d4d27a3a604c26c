#pragma once
// How many complete lines a text file holds and the FNV-1a hash of their
// bytes: what a checkpoint records of each series a run writes, and what a
// resume must find again in the folder (a checkpoint copied from another run
// does not match).
#include <cstdint>
#include <string_view>

namespace blendem {

struct RowsDigest {
  std::uint64_t lines = 0, hash = 0xcbf29ce484222325ull;
  void add(std::string_view text);  // whole lines, each ending in '\n'
  bool operator==(const RowsDigest&) const = default;
};

}  // namespace blendem

// labels.bin round trip, and a file whose declared count lies about its size.
#include "blendem/io/labels_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "blendem/core/input_error.hpp"

namespace blendem {
namespace {

namespace fs = std::filesystem;

TEST(LabelsFile, RoundTripAndALyingCount) {
  const fs::path path = fs::temp_directory_path() / ("blendem_labels_" + std::to_string(::getpid()) + ".bin");
  BedLabels l;
  l.median[0] = 0.01, l.median[1] = 0.02, l.median[2] = 0.125;
  l.bits = {0, 7, 3, 5, 1};
  write_labels(path.string(), l);
  const BedLabels r = read_labels(path.string());
  EXPECT_EQ(r.bits, l.bits);
  EXPECT_EQ(r.median[2], 0.125);
  // Declare 2^40 beads in a file that holds five: refused before any allocation.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(12);
    const std::uint64_t huge = 1ull << 40;
    f.write(reinterpret_cast<const char*>(&huge), sizeof huge);
  }
  EXPECT_THROW(read_labels(path.string()), InputError);
  fs::resize_file(path, 20);
  EXPECT_THROW(read_labels(path.string()), InputError);
  fs::remove(path);
}

}  // namespace
}  // namespace blendem

// Snapshots: a bed of one type is written as format version 1 (as before
// several materials existed), a bed of several types as version 2 with each
// bead's type after the radii; both read back, in id order.
#include "blendem/io/snapshot.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "blendem/particles/spawn.hpp"

namespace blendem {
namespace {

State bed(unsigned types) {
  MaterialTable table;
  table.materials.assign(types, Material{});
  table.materials.back().diameter = 3e-3;
  table.build_pair_laws();
  State s;
  for (unsigned i = 0; i < 10; ++i) add_particle(s.particles, table, i % types, {0.01 * i, 0, 0});
  return s;
}

TEST(Snapshot, OneTypeIsVersionOneSeveralAreVersionTwo) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "blendem_snapshot_test";
  std::filesystem::create_directories(dir);
  for (unsigned types : {1u, 3u}) {
    const State s = bed(types);
    const std::string path = (dir / ("snap" + std::to_string(types) + ".bin")).string();
    write_snapshot(path, s);
    EXPECT_EQ(std::filesystem::file_size(path), 40 + (types == 1 ? 84u : 86u) * 10);
    const Snapshot back = read_snapshot(path);
    ASSERT_EQ(back.type.size(), 10u);
    for (std::size_t i = 0; i < 10; ++i) {
      EXPECT_EQ(back.type[back.id[i]], s.particles.type[i]);
      EXPECT_EQ(back.radius[back.id[i]], s.particles.radius[i]);
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace blendem

// Filling the reference mixer with Table 1 beads (SPEC §5): the paper's
// placements of 700 000 and 1 000 000 beads, and 50 000 beads that settle to
// rest without overlaps above 1% of d. The mixer's grids are baked once per
// build into build/test-cache.
#include <gtest/gtest.h>

#include "blendem/fill/bed_report.hpp"
#include "blendem/fill/median_labels.hpp"
#include "blendem/fill/free_space.hpp"
#include "blendem/fill/settle.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/io/case_file.hpp"
#include "blendem/integrate/leaks.hpp"

namespace blendem {
namespace {

Case table1_mixer(std::size_t count, const std::string& extra = "") {
  CaseLoadOptions options;
  options.cache_dir = BLENDEM_TEST_CACHE;
  return load_case_text("[mixer]\ntype = \"ribbon_mixer\"\n[particles]\ncount = " + std::to_string(count) +
                            "\nlattice = \"fcc\"\nspacing = \"1.65 mm\"\njitter = \"0.07 mm\"\n" + extra,
                        "mixer.toml", options);
}

class PaperFill : public ::testing::TestWithParam<std::size_t> {};

TEST_P(PaperFill, PlacementSucceedsInTheReferenceCasing) {
  const Case c = table1_mixer(GetParam());
  const State state = place_particles(c.model, c.particles);
  ASSERT_EQ(state.particles.size(), GetParam());
  // Every bead clear of every wall (the lattice itself keeps them clear of each other).
  std::size_t touching = 0;
  for (const Vec3& r : state.particles.position) touching += !is_free(c.model, r, 0.75e-3);
  EXPECT_EQ(touching, 0u);
  EXPECT_EQ(count_leaks(c.model, state), 0u);
  const BedReport bed = bed_report(c.model, state, 1.5e-3);
  std::printf("%zu beads: bed height %.1f mm, fill fraction %.1f%%, solids fraction %.3f, free volume %.3f L\n",
              GetParam(), bed.bed_height * 1e3, bed.fill_fraction * 100, bed.solids_fraction, bed.free_volume * 1e3);
  EXPECT_NEAR(bed.free_volume, 3.934e-3 - 0.058e-3, 0.01e-3);  // casing less blade
  EXPECT_GT(bed.fill_fraction, 0.3);
  EXPECT_LT(bed.fill_fraction, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperFill, ::testing::Values(700'000, 1'000'000));

TEST(MixerFill, FiftyThousandBeadsSettleWithoutOverlaps) {
  Case c = table1_mixer(50'000, "[simulation]\ntime_step = \"1e-5 s\"\n");
  State state = place_particles(c.model, c.particles);
  FillSettings fill;
  fill.rest_speed = 5e-3;
  fill.max_time = 1.0;
  const SettleReport r = settle_bed(c.model, state, fill);
  initialize(c.model, state);
  std::printf("settled in %.3f s (%llu steps) to %.2f mm/s; largest overlap %.3f%% of d\n", r.time,
              static_cast<unsigned long long>(r.steps), r.rest_speed * 1e3,
              state.diagnostics.max_overlap_fraction * 100);
  EXPECT_TRUE(r.at_rest);
  EXPECT_EQ(state.step, 0u);  // the mixing starts at t = 0
  EXPECT_LT(state.diagnostics.max_overlap_fraction, 0.01);
  EXPECT_EQ(count_leaks(c.model, state), 0u);
  const BedLabels labels = label_by_median(state.particles);
  std::size_t above[3] = {0, 0, 0};
  for (std::uint8_t b : labels.bits)
    for (int a = 0; a < 3; ++a) above[a] += (b >> a) & 1;
  for (int a = 0; a < 3; ++a) EXPECT_EQ(above[a], 25'000u);
}

}  // namespace
}  // namespace blendem

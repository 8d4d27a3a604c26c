// `blendem sdf` writes what it says: a box meshed, baked by the command into
// blendem's .sdf and into an OpenVDB .vdb, both read back (our reader, and
// OpenVDB's own) and sampled against the box's exact signed distance at points
// spread over the band around it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "blendem/geometry/mesh_shapes.hpp"
#include "blendem/geometry/stl_writer.hpp"
#include "blendem/io/sdf_file.hpp"
#include "blendem/walls/sdf_grid.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

// The box [lo, hi]: the exact signed distance, positive outside.
constexpr double kLo = 0.002, kHi = 0.022;
double box_distance(Vec3 r) {
  const double qx = std::fabs(r.x - 0.5 * (kLo + kHi)) - 0.5 * (kHi - kLo);
  const double qy = std::fabs(r.y - 0.5 * (kLo + kHi)) - 0.5 * (kHi - kLo);
  const double qz = std::fabs(r.z - 0.5 * (kLo + kHi)) - 0.5 * (kHi - kLo);
  const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0), std::max(qz, 0.0));
  return outside + std::min(std::max({qx, qy, qz}), 0.0);
}

// Whether r lies over a face of the box, at least two cells from its edges
// (where the distance is linear over every cell the sample reads).
bool over_face(Vec3 r, double spacing) {
  const double margin = 2 * spacing;
  const int outside_axes = (r.x < kLo || r.x > kHi) + (r.y < kLo || r.y > kHi) + (r.z < kLo || r.z > kHi);
  const int inner_axes = (r.x > kLo + margin && r.x < kHi - margin) + (r.y > kLo + margin && r.y < kHi - margin) +
                         (r.z > kLo + margin && r.z < kHi - margin);
  return outside_axes == 1 && inner_axes == 2;
}

class SdfExport : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("blendem_sdf_export_" + std::to_string(::getpid()));
  void SetUp() override {
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_stl_binary((dir / "box.stl").string(), box_mesh({kLo, kLo, kLo}, {kHi, kHi, kHi}), 1000.0);  // mm
  }
  void TearDown() override { fs::remove_all(dir); }
  int bake(const std::string& out) {
    const std::string cmd = std::string(BLENDEM_EXE) + " sdf " + (dir / "box.stl").string() +
                            " --unit mm --radius \"1 mm\" --out " + (dir / out).string() + " >/dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // Points outside the box within `band` of it: near faces, edges and corners.
  static std::vector<Vec3> band_points(double band) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(kLo - band, kHi + band);
    std::vector<Vec3> out;
    while (out.size() < 4000) {
      const Vec3 r{u(rng), u(rng), u(rng)};
      const double d = box_distance(r);
      if (d > 0.05e-3 && d < band) out.push_back(r);
    }
    return out;
  }
};

// Spacing 0.5 mm (half the radius), band 1 mm + 2 cells. Off the edges and
// corners the distance is linear and the trilinear interpolant holds it but
// for the float nodes; round an edge it is curved (radius ρ ≥ 0.05 mm here),
// where the interpolant errs more: 0.14 h (.sdf) and 0.19 h (.vdb) at worst
// over these points, bounded here by 0.25 h. An offset grid or a wrong
// spacing or sign errs over the faces too, where the bound is float round-off.
constexpr double kSpacing = 0.5e-3;

TEST_F(SdfExport, TheSdfFileReadBackHoldsTheBoxsDistance) {
  ASSERT_EQ(bake("box.sdf"), 0);
  const SdfGrid grid = read_sdf((dir / "box.sdf").string());
  EXPECT_DOUBLE_EQ(grid.spacing, kSpacing);
  const SdfGridView g = grid.view();
  double worst_face = 0, worst = 0;
  for (const Vec3& r : band_points(1e-3 + 2 * kSpacing - 0.1e-3)) {
    const double err = std::fabs(sample_grid(g, r).distance - box_distance(r));
    worst = std::max(worst, err);
    if (over_face(r, kSpacing)) worst_face = std::max(worst_face, err);
  }
  std::printf(".sdf: largest error %.3g mm (over faces %.3g mm)\n", worst * 1e3, worst_face * 1e3);
  EXPECT_LT(worst_face, 1e-5 * kSpacing);  // float nodes: ~1e-7 of the values
  EXPECT_LT(worst, 0.25 * kSpacing);
}

TEST_F(SdfExport, TheVdbFileReadByOpenVdbHoldsTheBoxsDistance) {
  ASSERT_EQ(bake("box.vdb"), 0);
  openvdb::initialize();
  openvdb::io::File file((dir / "box.vdb").string());
  file.open();
  const openvdb::GridBase::Ptr base = file.readGrid("phi");
  file.close();
  const openvdb::FloatGrid::Ptr vdb = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  ASSERT_TRUE(vdb);
  EXPECT_EQ(vdb->getGridClass(), openvdb::GRID_LEVEL_SET);
  EXPECT_NEAR(vdb->voxelSize()[0], kSpacing, 1e-12);
  const openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(*vdb);
  double worst = 0, worst_face = 0;
  for (const Vec3& r : band_points(1e-3 + kSpacing)) {
    const double err = std::fabs(sampler.wsSample(openvdb::Vec3R(r.x, r.y, r.z)) - box_distance(r));
    worst = std::max(worst, err);
    if (over_face(r, kSpacing)) worst_face = std::max(worst_face, err);
  }
  // Inside the box too (OpenVDB's sign: negative inside), near the faces.
  double worst_inside = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 r{kLo + 0.0002 + 0.0001 * (k % 5), 0.004 + 0.00007 * k, 0.012};
    const double phi = sampler.wsSample(openvdb::Vec3R(r.x, r.y, r.z));
    worst_inside = std::max(worst_inside, std::fabs(phi - box_distance(r)));
  }
  std::printf(".vdb: largest error %.3g mm outside (over faces %.3g mm), %.3g mm inside\n", worst * 1e3,
              worst_face * 1e3, worst_inside * 1e3);
  EXPECT_LT(worst_face, 1e-5 * kSpacing);
  EXPECT_LT(worst, 0.25 * kSpacing);
  EXPECT_LT(worst_inside, 1e-5 * kSpacing);
}

}  // namespace
}  // namespace blendem

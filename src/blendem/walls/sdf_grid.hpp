#pragma once
// A baked signed distance field: a sparse grid of bricks of 8³ cells, each
// brick storing its 9³ node values (its own corners included, so a sample
// reads one brick). Bricks away from the surface are not stored: a coarse
// index says whether such a region is free space or wall material. The hot
// loop reads the plain, read-only SdfGridView; the owning SdfGrid lives on the
// host (and, later, is copied to a device unchanged).
#include <cmath>
#include <cstdint>
#include <vector>

#include "blendem/core/host_device.hpp"
#include "blendem/core/vec3.hpp"
#include "blendem/walls/distance_sample.hpp"

namespace blendem {

inline constexpr int kBrickCells = 8;
inline constexpr int kBrickNodes = kBrickCells + 1;
inline constexpr int kBrickValues = kBrickNodes * kBrickNodes * kBrickNodes;
inline constexpr std::int32_t kFreeTile = -1;      // an unstored brick in free space
inline constexpr std::int32_t kMaterialTile = -2;  // an unstored brick inside wall material

struct SdfGridView {
  Vec3 origin;               // m, world position (body frame) of node (0, 0, 0)
  double spacing = 0;        // m
  double inv_spacing = 0;    // 1/m
  std::int32_t bricks[3] = {0, 0, 0};
  const std::int32_t* brick_index = nullptr;  // x fastest; ≥ 0: brick number; else a tile kind
  const float* values = nullptr;              // kBrickValues per brick, x fastest
  double free_value = 0;      // m, φ of free tiles: at least the band, so no contact
  double material_value = 0;  // m, φ of material tiles (< 0)
  double beyond_value = 0;    // m, φ outside the bricks' box
};

// φ (m) and ∇φ from the trilinear interpolant of the node values. Tiles and
// the region beyond the grid return a constant φ with an arbitrary unit
// gradient: far from the surface only φ's sign and size matter.
BLENDEM_HD inline DistanceSample sample_grid(const SdfGridView& g, Vec3 r) {
  const double px = (r.x - g.origin.x) * g.inv_spacing;
  const double py = (r.y - g.origin.y) * g.inv_spacing;
  const double pz = (r.z - g.origin.z) * g.inv_spacing;
  const double fx0 = std::floor(px), fy0 = std::floor(py), fz0 = std::floor(pz);
  const Vec3 up{0, 1, 0};
  const double nx = g.bricks[0] * kBrickCells, ny = g.bricks[1] * kBrickCells, nz = g.bricks[2] * kBrickCells;
  if (!(fx0 >= 0 && fy0 >= 0 && fz0 >= 0 && fx0 < nx && fy0 < ny && fz0 < nz)) return {g.beyond_value, up};
  const int ix = static_cast<int>(fx0), iy = static_cast<int>(fy0), iz = static_cast<int>(fz0);
  const int bx = ix / kBrickCells, by = iy / kBrickCells, bz = iz / kBrickCells;
  const std::int32_t b = g.brick_index[(static_cast<std::int64_t>(bz) * g.bricks[1] + by) * g.bricks[0] + bx];
  if (b < 0) return {b == kFreeTile ? g.free_value : g.material_value, up};
  const int lx = ix - bx * kBrickCells, ly = iy - by * kBrickCells, lz = iz - bz * kBrickCells;
  const float* c = g.values + static_cast<std::int64_t>(b) * kBrickValues + (lz * kBrickNodes + ly) * kBrickNodes + lx;
  constexpr int sy = kBrickNodes, sz = kBrickNodes * kBrickNodes;
  const double c000 = c[0], c100 = c[1], c010 = c[sy], c110 = c[sy + 1];
  const double c001 = c[sz], c101 = c[sz + 1], c011 = c[sz + sy], c111 = c[sz + sy + 1];
  const double tx = px - fx0, ty = py - fy0, tz = pz - fz0;
  // Along x first, then y, then z; the gradient is the interpolant's own.
  const double c00 = c000 + tx * (c100 - c000), c10 = c010 + tx * (c110 - c010);
  const double c01 = c001 + tx * (c101 - c001), c11 = c011 + tx * (c111 - c011);
  const double c0 = c00 + ty * (c10 - c00), c1 = c01 + ty * (c11 - c01);
  const double value = c0 + tz * (c1 - c0);
  const double dx00 = c100 - c000, dx10 = c110 - c010, dx01 = c101 - c001, dx11 = c111 - c011;
  const double dx0 = dx00 + ty * (dx10 - dx00), dx1 = dx01 + ty * (dx11 - dx01);
  const double gx = dx0 + tz * (dx1 - dx0);
  const double gy = (c10 - c00) + tz * ((c11 - c01) - (c10 - c00));
  const double gz = c1 - c0;
  return {value, {gx * g.inv_spacing, gy * g.inv_spacing, gz * g.inv_spacing}};
}

// The owning host copy; view() is what kernels get.
struct SdfGrid {
  Vec3 origin;
  double spacing = 0;
  std::int32_t bricks[3] = {0, 0, 0};
  std::vector<std::int32_t> brick_index;
  std::vector<float> values;
  double free_value = 0, material_value = 0, beyond_value = 0;

  SdfGridView view() const {
    SdfGridView v;
    v.origin = origin;
    v.spacing = spacing;
    v.inv_spacing = 1.0 / spacing;
    for (int a = 0; a < 3; ++a) v.bricks[a] = bricks[a];
    v.brick_index = brick_index.data();
    v.values = values.data();
    v.free_value = free_value;
    v.material_value = material_value;
    v.beyond_value = beyond_value;
    return v;
  }
  std::size_t stored_bricks() const { return values.size() / kBrickValues; }
  std::size_t bytes() const { return values.size() * sizeof(float) + brick_index.size() * sizeof(std::int32_t); }
  bool operator==(const SdfGrid& o) const {
    return origin == o.origin && spacing == o.spacing && bricks[0] == o.bricks[0] && bricks[1] == o.bricks[1] &&
           bricks[2] == o.bricks[2] && brick_index == o.brick_index && values == o.values &&
           free_value == o.free_value && material_value == o.material_value && beyond_value == o.beyond_value;
  }
};

}  // namespace blendem

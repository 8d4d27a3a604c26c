#include "blendem/fill/bed.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "blendem/core/constants.hpp"
#include "blendem/fill/free_space.hpp"

namespace blendem {

BedReport bed_report(const Model& model, const State& state, double h) {
  const ParticleStore& p = state.particles;
  BedReport r;
  std::vector<double> tops(p.size());
  double solids = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    tops[i] = p.position[i].y + p.radius[i];
    solids += 4.0 / 3.0 * kPi * p.radius[i] * p.radius[i] * p.radius[i];
  }
  if (!tops.empty()) {
    const std::size_t k = static_cast<std::size_t>(0.99 * (tops.size() - 1));
    std::nth_element(tops.begin(), tops.begin() + k, tops.end());
    r.bed_height = tops[k];
  }
  Vec3 lo, hi;
  container_box(model, lo, hi);
  const long nx = std::lround((hi.x - lo.x) / h), ny = std::lround((hi.y - lo.y) / h), nz = std::lround((hi.z - lo.z) / h);
  const double cell = (hi.x - lo.x) / nx * (hi.y - lo.y) / ny * (hi.z - lo.z) / nz;
  double free_all = 0, free_below = 0;
#pragma omp parallel for reduction(+ : free_all, free_below) schedule(dynamic, 1)
  for (long j = 0; j < ny; ++j) {
    const double y = lo.y + (j + 0.5) * (hi.y - lo.y) / ny;
    long count = 0;
    for (long k = 0; k < nz; ++k)
      for (long i = 0; i < nx; ++i)
        count += is_free(model, {lo.x + (i + 0.5) * (hi.x - lo.x) / nx, y, lo.z + (k + 0.5) * (hi.z - lo.z) / nz}, 0);
    free_all += count * cell;
    if (y < r.bed_height) free_below += count * cell;
  }
  r.free_volume = free_all;
  r.fill_fraction = free_all > 0 ? free_below / free_all : 0;
  r.solids_fraction = free_below > 0 ? solids / free_below : 0;
  return r;
}

BedLabels label_by_median(const ParticleStore& p) {
  BedLabels out;
  const std::size_t n = p.size();
  std::uint64_t max_id = 0;
  for (std::size_t i = 0; i < n; ++i) max_id = std::max<std::uint64_t>(max_id, p.id[i]);
  out.bits.assign(n ? max_id + 1 : 0, 0);
  std::vector<std::size_t> order(n);
  for (int a = 0; a < 3; ++a) {
    auto coord = [&](std::size_t i) { return a == 0 ? p.position[i].x : a == 1 ? p.position[i].y : p.position[i].z; };
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t u, std::size_t v) {
      return coord(u) < coord(v) || (coord(u) == coord(v) && p.id[u] < p.id[v]);
    });
    const std::size_t half = n / 2;
    for (std::size_t k = half; k < n; ++k) out.bits[p.id[order[k]]] |= static_cast<std::uint8_t>(1u << a);
    if (n) out.median[a] = n % 2 ? coord(order[half]) : 0.5 * (coord(order[half - 1]) + coord(order[half]));
  }
  return out;
}

}  // namespace blendem

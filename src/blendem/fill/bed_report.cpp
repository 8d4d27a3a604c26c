#include "blendem/fill/bed_report.hpp"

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
  // Whole counts, so that the sums do not depend on which thread took which
  // layer (a sum of volumes in a dynamic schedule moved in the last bit).
  long free_all_cells = 0, free_below_cells = 0;
#pragma omp parallel for reduction(+ : free_all_cells, free_below_cells) schedule(dynamic, 1)
  for (long j = 0; j < ny; ++j) {
    const double y = lo.y + (j + 0.5) * (hi.y - lo.y) / ny;
    long count = 0;
    for (long k = 0; k < nz; ++k)
      for (long i = 0; i < nx; ++i)
        count += is_free(model, {lo.x + (i + 0.5) * (hi.x - lo.x) / nx, y, lo.z + (k + 0.5) * (hi.z - lo.z) / nz}, 0);
    free_all_cells += count;
    if (y < r.bed_height) free_below_cells += count;
  }
  const double free_all = static_cast<double>(free_all_cells) * cell;
  const double free_below = static_cast<double>(free_below_cells) * cell;
  r.free_volume = free_all;
  r.fill_fraction = free_all > 0 ? free_below / free_all : 0;
  r.solids_fraction = free_below > 0 ? solids / free_below : 0;
  return r;
}

}  // namespace blendem

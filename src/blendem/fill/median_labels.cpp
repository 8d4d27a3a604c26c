#include "blendem/fill/median_labels.hpp"

#include <algorithm>
#include <numeric>

namespace blendem {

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

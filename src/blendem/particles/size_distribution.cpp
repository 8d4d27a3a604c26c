#include "blendem/particles/size_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace blendem {

double SizeDistribution::smallest() const {
  switch (kind) {
    case SizeKind::fixed: return diameter;
    case SizeKind::sieve: return sieve_edges.front();
    default: return min;
  }
}

double SizeDistribution::largest() const {
  switch (kind) {
    case SizeKind::fixed: return diameter;
    case SizeKind::sieve: return sieve_edges.back();
    default: return max;
  }
}

std::vector<double> SizeDistribution::sieve_number_fractions() const {
  std::vector<double> n(sieve_mass_fractions.size());
  double total = 0;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const double a = sieve_edges[k], b = sieve_edges[k + 1];
    const double mean_cube = (b * b * b * b - a * a * a * a) / (4 * (b - a));  // of d uniform in [a, b)
    n[k] = sieve_mass_fractions[k] / mean_cube;
    total += n[k];
  }
  for (double& x : n) x /= total;
  return n;
}

std::vector<double> sample_diameters(const SizeDistribution& size, std::size_t count, std::uint64_t seed) {
  std::vector<double> d(count, size.diameter);
  if (size.kind == SizeKind::fixed) return d;
  std::mt19937_64 rng(seed ^ 0x5157e5c0ffee5eedULL);  // not the lattice jitter's stream
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Truncated by rejection: the case checks that the cut-offs keep a fair share.
  const auto truncated = [&](auto&& draw) {
    for (;;) {
      const double x = draw();
      if (x >= size.min && x <= size.max) return x;
    }
  };
  if (size.kind == SizeKind::normal) {
    std::normal_distribution<double> normal(size.mean, size.std_dev);
    for (double& x : d) x = truncated([&] { return normal(rng); });
  } else if (size.kind == SizeKind::lognormal) {
    std::normal_distribution<double> normal(std::log(size.median), std::log(size.geometric_std));
    for (double& x : d) x = truncated([&] { return std::exp(normal(rng)); });
  } else {
    const std::vector<double> fractions = size.sieve_number_fractions();
    std::discrete_distribution<std::size_t> pick(fractions.begin(), fractions.end());
    for (double& x : d) {
      const std::size_t k = pick(rng);
      x = size.sieve_edges[k] + unit(rng) * (size.sieve_edges[k + 1] - size.sieve_edges[k]);
    }
  }
  return d;
}

double volume_mean_diameter(const std::vector<double>& diameters) {
  double sum = 0;
  for (double x : diameters) sum += x * x * x;
  return diameters.empty() ? 0 : std::cbrt(sum / static_cast<double>(diameters.size()));
}

}  // namespace blendem

// Each size distribution is met within its sampling error: counts per bin for
// the normal and log-normal (truncated) by number, mass per class for the
// sieve table; the same seed draws the same beads.
#include "blendem/particles/size_distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace blendem {
namespace {

constexpr std::size_t kBeads = 40000;

// Counts of `d` in the bins between `edges` against the expected shares `p`:
// each within four binomial standard deviations.
void expect_counts(const std::vector<double>& d, const std::vector<double>& edges, const std::vector<double>& p) {
  std::vector<double> count(p.size(), 0);
  for (double x : d)
    for (std::size_t k = 0; k < p.size(); ++k)
      if (x >= edges[k] && x < edges[k + 1]) ++count[k];
  const double n = static_cast<double>(d.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double sigma = std::sqrt(n * p[k] * (1 - p[k]));
    EXPECT_NEAR(count[k], n * p[k], 4 * sigma + 1) << "bin " << k << " [" << edges[k] << ", " << edges[k + 1] << ")";
  }
}

// Shares of the truncated distribution with CDF `cdf` in each bin.
std::vector<double> shares(const std::vector<double>& edges, double (*cdf)(double)) {
  std::vector<double> p;
  const double total = cdf(edges.back()) - cdf(edges.front());
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) p.push_back((cdf(edges[k + 1]) - cdf(edges[k])) / total);
  return p;
}

TEST(SizeDistribution, TruncatedNormalByNumber) {
  SizeDistribution s;
  s.kind = SizeKind::normal, s.mean = 1.5e-3, s.std_dev = 0.2e-3, s.min = 1.2e-3, s.max = 2.0e-3;
  const std::vector<double> d = sample_diameters(s, kBeads, 7);
  for (double x : d) ASSERT_TRUE(x >= s.min && x <= s.max) << x;
  const std::vector<double> edges{1.2e-3, 1.3e-3, 1.4e-3, 1.5e-3, 1.6e-3, 1.7e-3, 1.8e-3, 2.0e-3 + 1e-12};
  expect_counts(d, edges, shares(edges, [](double x) { return 0.5 * std::erfc(-(x - 1.5e-3) / (0.2e-3 * M_SQRT2)); }));
}

TEST(SizeDistribution, TruncatedLogNormalByNumber) {
  SizeDistribution s;
  s.kind = SizeKind::lognormal, s.median = 1e-3, s.geometric_std = 1.5, s.min = 0.5e-3, s.max = 3e-3;
  const std::vector<double> d = sample_diameters(s, kBeads, 7);
  for (double x : d) ASSERT_TRUE(x >= s.min && x <= s.max) << x;
  const std::vector<double> edges{0.5e-3, 0.7e-3, 0.9e-3, 1.0e-3, 1.2e-3, 1.5e-3, 2.0e-3, 3.0e-3 + 1e-12};
  expect_counts(d, edges, shares(edges, [](double x) {
    return 0.5 * std::erfc(-(std::log(x) - std::log(1e-3)) / (std::log(1.5) * M_SQRT2));
  }));
}

// The mass share of each sieve class within four standard errors (the
// delta method's: Var(f) ≈ Σ (m_i·(1_k − f))² / (Σ m)²).
TEST(SizeDistribution, SieveClassesByMass) {
  SizeDistribution s;
  s.kind = SizeKind::sieve;
  s.sieve_edges = {1.0e-3, 1.2e-3, 2.0e-3, 2.4e-3};  // a 1:2 binary mixture: the middle class is empty
  s.sieve_mass_fractions = {0.3, 0.0, 0.7};
  const std::vector<double> d = sample_diameters(s, kBeads, 3);
  double total = 0;
  std::vector<double> mass(3, 0);
  for (double x : d) {
    const double m = x * x * x;
    total += m;
    for (std::size_t k = 0; k < 3; ++k)
      if (x >= s.sieve_edges[k] && x < s.sieve_edges[k + 1]) mass[k] += m;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const double f = mass[k] / total;
    double var = 0;
    for (double x : d) {
      const bool in = x >= s.sieve_edges[k] && x < s.sieve_edges[k + 1];
      var += std::pow(x * x * x * ((in ? 1.0 : 0.0) - f), 2);
    }
    const double se = std::sqrt(var) / total;
    EXPECT_NEAR(f, s.sieve_mass_fractions[k], 4 * se + 1e-12) << "class " << k;
  }
  EXPECT_EQ(mass[1], 0.0);
  // The number shares that give those masses: n_k ∝ w_k / mean d³ of d uniform in the class.
  const std::vector<double> n = s.sieve_number_fractions();
  const auto mean_cube = [](double a, double b) { return (std::pow(b, 4) - std::pow(a, 4)) / (4 * (b - a)); };
  EXPECT_NEAR(n[0] / n[2], (0.3 / mean_cube(1.0e-3, 1.2e-3)) / (0.7 / mean_cube(2.0e-3, 2.4e-3)), 1e-9);
  EXPECT_NEAR(n[0] + n[1] + n[2], 1.0, 1e-12);
}

TEST(SizeDistribution, TheSameSeedDrawsTheSameBeads) {
  SizeDistribution s;
  s.kind = SizeKind::normal, s.mean = 1.5e-3, s.std_dev = 0.2e-3, s.min = 1.2e-3, s.max = 2.0e-3;
  EXPECT_EQ(sample_diameters(s, 100, 5), sample_diameters(s, 100, 5));
  EXPECT_NE(sample_diameters(s, 100, 5), sample_diameters(s, 100, 6));
  SizeDistribution fixed;
  fixed.diameter = 2e-3;
  for (double x : sample_diameters(fixed, 10, 1)) EXPECT_EQ(x, 2e-3);
  EXPECT_DOUBLE_EQ(volume_mean_diameter({1e-3, 1e-3}), 1e-3);
}

}  // namespace
}  // namespace blendem

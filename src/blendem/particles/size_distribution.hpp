#pragma once
// Bead sizes of a case: one diameter, a normal or log-normal distribution of
// the diameter (by number) cut off at a smallest and a largest size, or a
// table of sieve classes with the mass fraction of each.
#include <cstdint>
#include <string>
#include <vector>

namespace blendem {

enum class SizeKind { fixed, normal, lognormal, sieve };

struct SizeDistribution {
  SizeKind kind = SizeKind::fixed;
  double diameter = 0;        // m (fixed)
  double mean = 0, std_dev = 0;  // m, of d (normal)
  double median = 0, geometric_std = 1;  // m and σ_g > 1: ln d is normal with ln median, ln σ_g (lognormal)
  double min = 0, max = 0;    // m, the cut-offs (normal, lognormal): no bead outside [min, max]
  std::vector<double> sieve_edges;           // m, ascending: class k holds d in [edge k, edge k+1)
  std::vector<double> sieve_mass_fractions;  // one per class, summing to 1

  double smallest() const;  // m, the smallest diameter a bead can have
  double largest() const;   // m, the largest
  // The number fraction of each sieve class that gives its mass fraction when
  // d is uniform within the class (the mass of a class goes as its mean d³).
  std::vector<double> sieve_number_fractions() const;
};

// `count` diameters drawn from the distribution, the same for the same seed.
std::vector<double> sample_diameters(const SizeDistribution& size, std::size_t count, std::uint64_t seed);

// (mean of d³)^(1/3) of the diameters: the diameter of the mean bead volume, m.
double volume_mean_diameter(const std::vector<double>& diameters);

}  // namespace blendem

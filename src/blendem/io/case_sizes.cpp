#include "blendem/io/case_sizes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

namespace blendem {
namespace {

// The number density of d (normal, lognormal), up to a factor.
double density_of(const SizeDistribution& s, double d) {
  if (s.kind == SizeKind::normal) return std::exp(-0.5 * std::pow((d - s.mean) / s.std_dev, 2));
  const double z = (std::log(d) - std::log(s.median)) / std::log(s.geometric_std);
  return std::exp(-0.5 * z * z) / d;
}

// ∫ f(d)·density(d) dd over [min, max] by the midpoint rule (smooth, bounded).
double integral(const SizeDistribution& s, const std::function<double(double)>& f) {
  constexpr int n = 4000;
  const double h = (s.max - s.min) / n;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double d = s.min + (k + 0.5) * h;
    sum += f(d) * density_of(s, d);
  }
  return sum * h;
}

// The share of the untruncated distribution that lies within the cut-offs.
double kept_share(const SizeDistribution& s) {
  if (s.kind == SizeKind::normal) {
    const auto cdf = [&](double d) { return 0.5 * std::erfc(-(d - s.mean) / (s.std_dev * std::sqrt(2.0))); };
    return cdf(s.max) - cdf(s.min);
  }
  const auto cdf = [&](double d) {
    return 0.5 * std::erfc(-(std::log(d) - std::log(s.median)) / (std::log(s.geometric_std) * std::sqrt(2.0)));
  };
  return cdf(s.max) - cdf(s.min);
}

std::string percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g%%", 100 * share);
  return text;
}

}  // namespace

SizeDistribution read_size_distribution(CaseTable& t) {
  SizeDistribution s;
  const std::string kind = t.choice("distribution", "fixed", {"fixed", "normal", "lognormal", "sieve"});
  // Each kind's keys; another kind's key is refused, naming its kind.
  const std::map<std::string, std::vector<std::string>> keys = {
      {"fixed", {"diameter"}},
      {"normal", {"mean", "std", "min", "max"}},
      {"lognormal", {"median", "geometric_std", "min", "max"}},
      {"sieve", {"edges", "mass_fractions"}}};
  for (const auto& [other, list] : keys)
    for (const std::string& key : list) {
      const auto& own = keys.at(kind);
      if (t.has(key) && std::find(own.begin(), own.end(), key) == own.end())
        t.fail(key, "is a key of distribution = \"" + other + "\", not of \"" + kind + "\"");
    }
  const auto required = [&](const std::string& key) {
    if (!t.has(key)) t.fail("", "distribution = \"" + kind + "\" needs " + key);
    return t.quantity(key, dim::length, 0, positive());
  };
  if (kind == "fixed") {
    s.kind = SizeKind::fixed;
    s.diameter = required("diameter");
  } else if (kind == "normal" || kind == "lognormal") {
    if (kind == "normal") {
      s.kind = SizeKind::normal;
      s.mean = required("mean");
      s.std_dev = required("std");
    } else {
      s.kind = SizeKind::lognormal;
      s.median = required("median");
      if (!t.has("geometric_std")) t.fail("", "distribution = \"lognormal\" needs geometric_std (σ_g > 1)");
      s.geometric_std = t.number("geometric_std", 1, {1, 1e300, true, false});
    }
    s.min = required("min");
    s.max = required("max");
    if (s.max <= s.min) t.fail("max", "must exceed min");
    const double share = kept_share(s);
    if (!(share >= 1e-3))
      t.fail("min", "the cut-offs [min, max] keep " + percent(share) +
                        " of the distribution: no bead, or too few to draw (at least 0.1%)");
  } else {
    s.kind = SizeKind::sieve;
    if (!t.has("edges")) t.fail("", "distribution = \"sieve\" needs edges (the class limits, ascending)");
    if (!t.has("mass_fractions")) t.fail("", "distribution = \"sieve\" needs mass_fractions (one a class)");
    s.sieve_edges = t.quantities("edges", dim::length, positive());
    s.sieve_mass_fractions = t.numbers("mass_fractions", {}, non_negative());
    if (s.sieve_edges.size() < 2) t.fail("edges", "needs at least two limits (one class)");
    for (std::size_t k = 1; k < s.sieve_edges.size(); ++k)
      if (!(s.sieve_edges[k] > s.sieve_edges[k - 1])) t.fail("edges", "must ascend strictly");
    if (s.sieve_mass_fractions.size() + 1 != s.sieve_edges.size())
      t.fail("mass_fractions", "needs one fraction a class: " + std::to_string(s.sieve_edges.size() - 1) +
                                   " for these edges, " + std::to_string(s.sieve_mass_fractions.size()) + " given");
    double sum = 0;
    for (double f : s.sieve_mass_fractions) sum += f;
    if (std::fabs(sum - 1) > 1e-6) {
      char text[64];
      std::snprintf(text, sizeof text, "must sum to 1 (they sum to %.6g)", sum);
      t.fail("mass_fractions", text);
    }
  }
  t.finish();
  return s;
}

double expected_volume_mean_diameter(const SizeDistribution& s) {
  switch (s.kind) {
    case SizeKind::fixed: return s.diameter;
    case SizeKind::sieve: {
      const std::vector<double> n = s.sieve_number_fractions();
      double cube = 0;
      for (std::size_t k = 0; k < n.size(); ++k) {
        const double a = s.sieve_edges[k], b = s.sieve_edges[k + 1];
        cube += n[k] * (b * b * b * b - a * a * a * a) / (4 * (b - a));
      }
      return std::cbrt(cube);
    }
    default:
      return std::cbrt(integral(s, [](double d) { return d * d * d; }) / integral(s, [](double) { return 1.0; }));
  }
}

}  // namespace blendem

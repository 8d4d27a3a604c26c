#pragma once
// Deterministic parallel sums: the range is cut into blocks of a fixed size that
// does not depend on the thread count; each block is summed in order and the
// block sums are added in order. So a diagnostic (kinetic energy, a body's
// torque) is bitwise the same on 1 or N threads.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace blendem {

inline constexpr std::size_t kReduceBlock = 2048;

inline std::size_t reduce_block_count(std::size_t n) { return (n + kReduceBlock - 1) / kReduceBlock; }

// Sums value(i) for i in [0, n). `Value` returns a type with += and a zero default.
template <class T, class Value>
T deterministic_sum(std::size_t n, Value value) {
  const std::size_t blocks = reduce_block_count(n);
  std::vector<T> partial(blocks);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < static_cast<std::ptrdiff_t>(blocks); ++b) {
    T sum{};
    const std::size_t end = std::min(n, (b + 1) * kReduceBlock);
    for (std::size_t i = b * kReduceBlock; i < end; ++i) sum += value(i);
    partial[b] = sum;
  }
  T total{};
  for (const T& p : partial) total += p;
  return total;
}

}  // namespace blendem

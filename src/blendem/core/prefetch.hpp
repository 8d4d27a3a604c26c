#pragma once
// A software prefetch of the cache line holding `address` (for writing with
// kWrite). GCC 12 drops __builtin_prefetch in loops whose results it deems
// unused (the binary of docs/bench-log/2026-12-15.md held no prefetch at all), so on x86 the
// instruction is written out.
namespace blendem {

template <bool kWrite = false>
inline void prefetch(const void* address) {
#if defined(__x86_64__) && defined(__GNUC__)
  if constexpr (kWrite)
    asm volatile("prefetchw %0" : : "m"(*static_cast<const char*>(address)));
  else
    asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(address)));
#else
  __builtin_prefetch(address, kWrite ? 1 : 0);
#endif
}

}  // namespace blendem

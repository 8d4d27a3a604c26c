#pragma once
// Marks functions that must compile for both the host and a future CUDA device
// build. Kernels carry it; nothing else needs it.
#if defined(__CUDACC__)
#define BLENDEM_HD __host__ __device__
#else
#define BLENDEM_HD
#endif

// For the few small kernels a hot loop must not call out of line (the wall
// shapes' switch: GCC's size heuristic would keep it a call). Written before
// `inline`, so not CUDA's __forceinline__, which is `inline` itself.
#if defined(__GNUC__) || defined(__CUDACC__)
#define BLENDEM_FORCE_INLINE __attribute__((always_inline))
#else
#define BLENDEM_FORCE_INLINE
#endif

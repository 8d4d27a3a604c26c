#pragma once
// One binary for every x86-64 machine: a function marked BLENDEM_SIMD_CLONES
// is compiled for AVX-512, AVX2 and SSE2, and the loader picks the widest
// clone the CPU runs. Contraction into FMA is off for the whole build
// (CMakeLists), so every clone rounds as the scalar code does.
#if defined(__x86_64__) && !defined(BLENDEM_NATIVE_BUILD) && defined(__GNUC__) && !defined(__clang__)
#define BLENDEM_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define BLENDEM_SIMD_CLONES
#endif

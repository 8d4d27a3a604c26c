#pragma once
// Marks functions that must compile for both the host and a future CUDA device
// build. Kernels carry it; nothing else needs it.
#if defined(__CUDACC__)
#define BLENDEM_HD __host__ __device__
#else
#define BLENDEM_HD
#endif

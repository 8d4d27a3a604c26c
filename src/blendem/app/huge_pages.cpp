// The program's large arrays (particles, neighbor list, springs, SDF grids)
// on transparent huge pages where the kernel gives them only on request
// (Debian's default, `madvise`): the pair kernel's scattered reads of the
// partners and the wall kernel's of the grids then miss the TLB far less.
// Measured (docs/bench-log/2026-12-17.md): the mixer +5%, the beds within the noise.
// Only in the executable: the library and its tests keep the default
// allocator, and the sanitizer builds their own.
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define BLENDEM_NO_HUGE_PAGES
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define BLENDEM_NO_HUGE_PAGES
#endif
#endif

#if defined(__linux__) && !defined(BLENDEM_NO_HUGE_PAGES)
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
// Smaller ones would spend address space on the alignment for little TLB reach.
constexpr std::size_t kHugeFrom = 2 * kHugePage;

void* allocate(std::size_t size) {
  if (size >= kHugeFrom) {
    // Aligned to a huge page and advised before the first touch, so that its
    // faults take huge pages for all but the last part-filled one (not
    // rounded up: that would add up to 2 MB an array to the memory in use).
    void* p = nullptr;
    if (posix_memalign(&p, kHugePage, size) == 0) {
      madvise(p, size, MADV_HUGEPAGE);  // a hint: where refused, plain pages
      return p;
    }
  }
  return std::malloc(size == 0 ? 1 : size);
}

}  // namespace

// Every allocation comes from malloc or posix_memalign, so free releases any.
void* operator new(std::size_t size) {
  if (void* p = allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#endif

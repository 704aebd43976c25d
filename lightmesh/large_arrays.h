#pragma once
// Allocators for the light mesh's large arrays (values, the search's per-triangle tables): in
// huge pages where the system grants them on request (transparent huge pages in madvise mode,
// as on the bench machines), one page fault per 2 MB instead of per 4 kB. On the far view the
// faults of 110 MB of values cost more than writing them.

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace lmm {

template <class T>
struct LargeArrayAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = LargeArrayAllocator<U>;
  };
  LargeArrayAllocator() = default;
  template <class U>
  LargeArrayAllocator(const LargeArrayAllocator<U>&) noexcept {}

  // Mapped on their own rather than from the heap: freed, they go back to the system at once
  // (an aligned heap block stays in the allocator's arenas, and a long run, the bench, grew by
  // hundreds of MB).
  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kLargeBytes) return std::allocator<T>::allocate(n);
    const size_t rounded = round_up(bytes);
    // One huge page more than needed, so that a 2 MB aligned run of `rounded` bytes lies within.
    void* raw = mmap(nullptr, rounded + kHugePage, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t start = reinterpret_cast<uintptr_t>(raw);
    const uintptr_t aligned = (start + kHugePage - 1) & ~uintptr_t(kHugePage - 1);
    if (aligned > start) munmap(raw, aligned - start);
    const uintptr_t end = start + rounded + kHugePage, kept_end = aligned + rounded;
    if (end > kept_end) munmap(reinterpret_cast<void*>(kept_end), end - kept_end);
    madvise(reinterpret_cast<void*>(aligned), rounded, MADV_HUGEPAGE);  // a hint only
    return reinterpret_cast<T*>(aligned);
  }
  void deallocate(T* p, size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kLargeBytes)
      std::allocator<T>::deallocate(p, n);
    else
      munmap(p, round_up(bytes));
  }
  static constexpr size_t kHugePage = size_t(2) << 20, kLargeBytes = size_t(8) << 20;
  static size_t round_up(size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }
};

// The same, and resize() leaves new elements uninitialised: for arrays written in parallel
// right after (a zero fill first, 110 MB on the far view, ran on one thread).
template <class T>
struct UninitialisedAllocator : LargeArrayAllocator<T> {
  template <class U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <class U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using LargeVector = std::vector<T, LargeArrayAllocator<T>>;

}  // namespace lmm

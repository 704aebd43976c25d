#pragma once
// Allocators for the light mesh's large arrays (values, the search's per-triangle tables): in
// huge pages where the system grants them on request (transparent huge pages in madvise mode,
// as on the bench machines), one page fault per 2 MB instead of per 4 kB. On the far view the
// faults of 110 MB of values cost more than writing them.

#include <sys/mman.h>

#include <cstddef>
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

  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kLargeBytes) return std::allocator<T>::allocate(n);
    const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (!p) throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without huge pages, ordinary pages
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
    if (n * sizeof(T) < kLargeBytes)
      std::allocator<T>::deallocate(p, n);
    else
      std::free(p);
  }
  static constexpr size_t kHugePage = size_t(2) << 20, kLargeBytes = size_t(8) << 20;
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

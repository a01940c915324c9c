#pragma once
// Replaces the global allocation functions with malloc/free plus a counter, to prove that hot paths
// never allocate. Include in exactly ONE source of an executable (test_alloc.cpp, test_cvode.cpp).
// Every form is replaced, nothrow and array ones included: a form left to the runtime (or to
// AddressSanitizer's interceptors) would allocate with its own allocator and be freed by our
// operator delete, which ASan reports as an alloc-dealloc mismatch. The aligned (align_val_t) forms
// are left alone, new and delete together, so they stay a matched pair.
#include <atomic>
#include <cstdlib>
#include <new>

namespace qct_alloc {
inline std::atomic<long> count{0};
inline void* counted_malloc(std::size_t n) noexcept {
  ++count;
  return std::malloc(n ? n : 1);
}
}  // namespace qct_alloc

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // our new is malloc, our delete is free
#endif
void* operator new(std::size_t n) {
  if (void* p = qct_alloc::counted_malloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return qct_alloc::counted_malloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return qct_alloc::counted_malloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

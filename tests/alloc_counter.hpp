// Heap-allocation counter for the "does not allocate" tests (STYLE: no allocation in hot loops).
//
// Including this header DEFINES, in the including translation unit, the process's malloc family
// (malloc, calloc, realloc, posix_memalign, aligned_alloc, memalign) and the replaceable global
// operator new / new[] / delete / delete[]. Every call of the malloc family, and so every
// operator new (it allocates through malloc here; libstdc++'s own aligned and nothrow forms end
// in malloc / aligned_alloc too), adds one to a single process-wide counter, from every thread
// and from inside the libraries as well (Eigen's aligned_malloc goes through malloc). glibc
// only: the real allocator is reached through __libc_malloc & co.
//
// Include it from exactly ONE translation unit per executable (each tests/test_*.cpp is its own
// program, see tests/CMakeLists.txt); a second one would not link (duplicate malloc).
//
// The header also adds the test AllocationCounter.SeesMallocEigenAndOperatorNew to the program,
// so that every no-allocation test in it is known to be able to fail.
#ifndef ARMTUNE_TESTS_ALLOC_COUNTER_HPP
#define ARMTUNE_TESTS_ALLOC_COUNTER_HPP

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

// The allocator the counted functions forward to: glibc's, or — in an AddressSanitizer build
// (the debug preset), where free() is ASan's — ASan's own entry points, so that every block is
// still allocated and freed by the same allocator.
#if defined(__SANITIZE_ADDRESS__)
extern "C" {
void* __interceptor_malloc(std::size_t);
void* __interceptor_calloc(std::size_t, std::size_t);
void* __interceptor_realloc(void*, std::size_t);
int __interceptor_posix_memalign(void**, std::size_t, std::size_t);
void* __interceptor_aligned_alloc(std::size_t, std::size_t);
void* __interceptor_memalign(std::size_t, std::size_t);
}
#define ARMTUNE_REAL_MALLOC(n) __interceptor_malloc(n)
#define ARMTUNE_REAL_CALLOC(c, n) __interceptor_calloc(c, n)
#define ARMTUNE_REAL_REALLOC(p, n) __interceptor_realloc(p, n)
#define ARMTUNE_REAL_POSIX_MEMALIGN(o, a, n) __interceptor_posix_memalign(o, a, n)
#define ARMTUNE_REAL_ALIGNED_ALLOC(a, n) __interceptor_aligned_alloc(a, n)
#define ARMTUNE_REAL_MEMALIGN(a, n) __interceptor_memalign(a, n)
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}
#define ARMTUNE_REAL_MALLOC(n) __libc_malloc(n)
#define ARMTUNE_REAL_CALLOC(c, n) __libc_calloc(c, n)
#define ARMTUNE_REAL_REALLOC(p, n) __libc_realloc(p, n)
#define ARMTUNE_REAL_POSIX_MEMALIGN(o, a, n) ((*(o) = __libc_memalign(a, n)) ? 0 : 12 /* ENOMEM */)
#define ARMTUNE_REAL_ALIGNED_ALLOC(a, n) __libc_memalign(a, n)
#define ARMTUNE_REAL_MEMALIGN(a, n) __libc_memalign(a, n)
#endif

namespace armtune::test {
namespace detail {
// Constant-initialised, so allocations made before main() are counted safely.
inline std::atomic<long> g_heap_allocations{0};
// Not instrumented by AddressSanitizer: ASan calls malloc while it sets itself up, before its
// shadow memory exists.
[[gnu::no_sanitize_address]] inline void note_heap_allocation() noexcept {
  g_heap_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace detail

// Heap allocations of the whole process (all threads) since it started.
inline long heap_allocations() noexcept { return detail::g_heap_allocations.load(std::memory_order_relaxed); }

// Counts the process's heap allocations from construction until stop() (or until now, while
// not stopped). Armed only around the code under test: `AllocationCount c; work(); c.stop();
// EXPECT_EQ(c.count(), 0);`.
class AllocationCount {
 public:
  AllocationCount() noexcept : start_(heap_allocations()) {}
  // Freezes the count (later calls keep the first stop) and returns it.
  long stop() noexcept {
    if (!stopped_) {
      end_ = heap_allocations();
      stopped_ = true;
    }
    return count();
  }
  // Allocations between construction and stop() (or now, if not stopped).
  long count() const noexcept { return (stopped_ ? end_ : heap_allocations()) - start_; }

 private:
  long start_;
  long end_ = 0;
  bool stopped_ = false;
};

}  // namespace armtune::test

// ---- the interposed malloc family --------------------------------------------------------------
extern "C" {
[[gnu::no_sanitize_address]] void* malloc(std::size_t n) noexcept {
  armtune::test::detail::note_heap_allocation();
  return ARMTUNE_REAL_MALLOC(n);
}
[[gnu::no_sanitize_address]] void* calloc(std::size_t c, std::size_t n) noexcept {
  armtune::test::detail::note_heap_allocation();
  return ARMTUNE_REAL_CALLOC(c, n);
}
[[gnu::no_sanitize_address]] void* realloc(void* p, std::size_t n) noexcept {
  armtune::test::detail::note_heap_allocation();
  return ARMTUNE_REAL_REALLOC(p, n);
}
[[gnu::no_sanitize_address]] int posix_memalign(void** out, std::size_t align, std::size_t n) noexcept {
  armtune::test::detail::note_heap_allocation();
  return ARMTUNE_REAL_POSIX_MEMALIGN(out, align, n);
}
[[gnu::no_sanitize_address]] void* aligned_alloc(std::size_t align, std::size_t n) noexcept {
  armtune::test::detail::note_heap_allocation();
  return ARMTUNE_REAL_ALIGNED_ALLOC(align, n);
}
[[gnu::no_sanitize_address]] void* memalign(std::size_t align, std::size_t n) noexcept {
  armtune::test::detail::note_heap_allocation();
  return ARMTUNE_REAL_MEMALIGN(align, n);
}
}

// ---- the replaced global operator new / delete (through the counted malloc) -------------------
// noinline: keeps GCC from pairing an inlined free() with operator new (-Wmismatched-new-delete).
[[gnu::noinline]] void* operator new(std::size_t size) {
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size) { return operator new(size); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace armtune::test {
namespace detail {
// The pointers go through a volatile, so the compiler cannot drop an allocation it sees freed.
inline void* volatile g_alloc_probe = nullptr;
}  // namespace detail

// The counter itself: it must see each entry of the malloc family, Eigen's heap (aligned_malloc ->
// malloc) and operator new, or the no-allocation tests of this program could not fail.
TEST(AllocationCounter, SeesMallocEigenAndOperatorNew) {
  using detail::g_alloc_probe;
  long before = heap_allocations();
  g_alloc_probe = std::malloc(64);
  std::free(g_alloc_probe);
  EXPECT_GE(heap_allocations() - before, 1) << "malloc";
  before = heap_allocations();
  g_alloc_probe = std::calloc(8, 8);
  g_alloc_probe = std::realloc(g_alloc_probe, 4096);
  std::free(g_alloc_probe);
  EXPECT_GE(heap_allocations() - before, 2) << "calloc + realloc";
  before = heap_allocations();
  void* aligned = nullptr;
  ASSERT_EQ(posix_memalign(&aligned, 64, 256), 0);
  g_alloc_probe = aligned;
  std::free(g_alloc_probe);
  g_alloc_probe = std::aligned_alloc(64, 256);
  std::free(g_alloc_probe);
  EXPECT_GE(heap_allocations() - before, 2) << "posix_memalign + aligned_alloc";

  before = heap_allocations();
  Eigen::VectorXd v(1000);
  v.setZero();
  const long mid = heap_allocations();
  auto* p = new double[10];
  p[0] = v[0];
  g_alloc_probe = p;
  const long after = heap_allocations();
  delete[] p;
  EXPECT_GE(mid - before, 1) << "Eigen";
  EXPECT_GE(after - mid, 1) << "operator new";

  AllocationCount window;
  g_alloc_probe = new int(3);
  delete static_cast<int*>(g_alloc_probe);
  EXPECT_GE(window.stop(), 1);
  const long frozen = window.count();
  g_alloc_probe = std::malloc(16);
  std::free(g_alloc_probe);
  EXPECT_EQ(window.count(), frozen) << "stop() freezes the count";
}

}  // namespace armtune::test

#endif  // ARMTUNE_TESTS_ALLOC_COUNTER_HPP

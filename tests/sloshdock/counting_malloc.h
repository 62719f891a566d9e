// Heap-allocation counting for the no-allocation tests: every malloc and calloc while
// g_count_mallocs is set adds one to g_mallocs. Any file of a test program may include this header
// for the counters; exactly one file per program defines SLOSHDOCK_DEFINE_COUNTING_MALLOC before
// including it, which installs the counting:
// - normally, malloc and calloc are replaced by versions that count and forward to glibc's own
//   allocator (exported as __libc_malloc and __libc_calloc); every C++ and Eigen allocation ends
//   there;
// - under AddressSanitizer, which owns malloc (a replacement would hand glibc's memory to the
//   sanitizer's free), the count is taken by the sanitizer's allocation hook instead, so the
//   no-allocation tests keep testing under scripts/test --sanitize.
#pragma once

#include <atomic>
#include <cstddef>

namespace sloshdock::testing {

inline std::atomic<bool> g_count_mallocs{false};
inline std::atomic<long> g_mallocs{0};

inline void CountMalloc() {
  if (g_count_mallocs.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace sloshdock::testing

#if defined(__SANITIZE_ADDRESS__)
#define SLOSHDOCK_TESTS_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SLOSHDOCK_TESTS_UNDER_ASAN 1
#endif
#endif

#ifdef SLOSHDOCK_DEFINE_COUNTING_MALLOC
#ifdef SLOSHDOCK_TESTS_UNDER_ASAN
// The sanitizer runtime's hook interface (<sanitizer/allocator_interface.h>, which GCC does not
// ship; the function is in libasan and in clang's runtime alike).
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void* pointer, std::size_t size),
    void (*free_hook)(const volatile void* pointer));
namespace {
void CountSanitizerMalloc(const volatile void*, std::size_t) { sloshdock::testing::CountMalloc(); }
void IgnoreSanitizerFree(const volatile void*) {}
[[maybe_unused]] const int g_malloc_hook_installed =
    __sanitizer_install_malloc_and_free_hooks(CountSanitizerMalloc, IgnoreSanitizerFree);
}  // namespace
#elif defined(__GLIBC__)
extern "C" void* __libc_malloc(std::size_t size) noexcept;
extern "C" void* __libc_calloc(std::size_t count, std::size_t size) noexcept;
extern "C" __attribute__((noinline)) void* malloc(std::size_t size) noexcept {
  sloshdock::testing::CountMalloc();
  return __libc_malloc(size);
}
extern "C" __attribute__((noinline)) void* calloc(std::size_t count, std::size_t size) noexcept {
  sloshdock::testing::CountMalloc();
  return __libc_calloc(count, size);
}
#endif
#endif  // SLOSHDOCK_DEFINE_COUNTING_MALLOC

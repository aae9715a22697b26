#pragma once
// A global operator new/delete replacement that counts heap allocations (into
// allocation_scope.hpp's counter), so tests can prove that a hot-path call allocates nothing.
// Include it in exactly one .cpp per test executable (the replacement functions must be defined
// once) via AMPC_DEFINE_ALLOCATION_COUNTER.

#include <allocation_scope.hpp>

#include <cstddef>
#include <cstdlib>
#include <new>

#define AMPC_DEFINE_ALLOCATION_COUNTER                                      \
  void* operator new(std::size_t size) {                                    \
    ++ampc::test::heap_allocations;                                         \
    if (void* p = std::malloc(size == 0 ? 1 : size)) return p;              \
    throw std::bad_alloc();                                                 \
  }                                                                         \
  void* operator new[](std::size_t size) {                                  \
    return operator new(size);                                              \
  }                                                                         \
  void* operator new(std::size_t size, std::align_val_t align) {            \
    ++ampc::test::heap_allocations;                                         \
    const std::size_t a = static_cast<std::size_t>(align);                  \
    if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;  \
    throw std::bad_alloc();                                                 \
  }                                                                         \
  void* operator new[](std::size_t size, std::align_val_t align) {          \
    return operator new(size, align);                                       \
  }                                                                         \
  void operator delete(void* p) noexcept {                                  \
    std::free(p);                                                           \
  }                                                                         \
  void operator delete[](void* p) noexcept {                                \
    std::free(p);                                                           \
  }                                                                         \
  void operator delete(void* p, std::size_t) noexcept {                     \
    std::free(p);                                                           \
  }                                                                         \
  void operator delete[](void* p, std::size_t) noexcept {                   \
    std::free(p);                                                           \
  }                                                                         \
  void operator delete(void* p, std::align_val_t) noexcept {                \
    std::free(p);                                                           \
  }                                                                         \
  void operator delete[](void* p, std::align_val_t) noexcept {              \
    std::free(p);                                                           \
  }                                                                         \
  void operator delete(void* p, std::size_t, std::align_val_t) noexcept {   \
    std::free(p);                                                           \
  }                                                                         \
  void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { \
    std::free(p);                                                           \
  }

/// @file alloc.h
/// The allocator libwham uses for every allocation it makes.
///
/// By default that is the C library's malloc/calloc/realloc/free. An
/// application may install its own (a pool, a tracking allocator, one that
/// fails on purpose in tests) before it creates any wham object; objects
/// must be destroyed under the allocator that created them. Like the
/// allocator hooks of SQLite or SuiteSparse, this is process-wide state:
/// set it once, at start-up, from one thread.
#ifndef WHAM_ALLOC_H
#define WHAM_ALLOC_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// A set of allocation functions with the semantics of the C library's.
typedef struct wham_allocator {
  void *(*malloc_fn)(size_t size);
  void *(*calloc_fn)(size_t count, size_t size);
  void *(*realloc_fn)(void *ptr, size_t size);
  void (*free_fn)(void *ptr);
} wham_allocator;

/// Install an allocator; NULL restores the C library's.
void wham_set_allocator(const wham_allocator *a);

/// The allocator in force.
wham_allocator wham_get_allocator(void);

/// Allocation through the allocator in force (what libwham calls itself).
void *wham_malloc(size_t size);
void *wham_calloc(size_t count, size_t size);
void *wham_realloc(void *ptr, size_t size);
void wham_free(void *ptr);

#ifdef __cplusplus
}
#endif
#endif

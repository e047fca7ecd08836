/// @file alloc.h
/// The allocator libwham uses for every allocation it makes.
///
/// By default that is the C library's malloc/calloc/realloc/free. An
/// application may install its own (a pool, a tracking allocator, one that
/// fails on purpose in tests) before it creates any wham object; objects
/// must be destroyed under the allocator that created them. Like the
/// allocator hooks of SQLite or SuiteSparse, this is process-wide state:
/// set it once, at start-up, from one thread.
///
/// What it does not cover. libwham's dependencies allocate on their own:
/// - KLU (the sparse back end of the LCP solver, lcp.h) allocates through
///   SuiteSparse's process-wide hooks, `SuiteSparse_config.malloc_func`,
///   `calloc_func`, `realloc_func` and `free_func`. libwham leaves them
///   alone, since other code in the process may use SuiteSparse too; an
///   application that wants KLU's memory under its allocator sets them to
///   the same functions (the allocation-failure test does).
/// - libyaml (the scene loader), NLopt (the torque ranges of statics.h) and
///   Eigen (small dense factorizations) call malloc or operator new
///   directly. A failure there is still reported, as WHAM_ERR_NO_MEMORY or
///   the failing module's error status.
///
/// Every create or load function of libwham returns WHAM_ERR_NO_MEMORY (or
/// NULL, where it returns a pointer) when an allocation fails, frees what it
/// had taken and leaves no object behind; tests/test_alloc_fail.c checks
/// this by failing each allocation in turn.
#ifndef WHAM_ALLOC_H
#define WHAM_ALLOC_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/// A set of allocation functions with the semantics of the C library's.
typedef struct wham_allocator {
  void *(*malloc_fn)(size_t size);              ///< like malloc; NULL when out of memory
  void *(*calloc_fn)(size_t count, size_t size); ///< like calloc (zeroed memory); NULL when out of memory
  void *(*realloc_fn)(void *ptr, size_t size);  ///< like realloc; NULL (ptr untouched) when out of memory
  void (*free_fn)(void *ptr);                   ///< like free
} wham_allocator;

/// Install an allocator (copied); NULL, or one with a NULL member, restores
/// the C library's.
void wham_set_allocator(const wham_allocator *a);

/// The allocator in force.
wham_allocator wham_get_allocator(void);

/// malloc through the allocator in force (what libwham calls itself); a
/// size of 0 asks for 1 byte, so that NULL always means out of memory.
void *wham_malloc(size_t size);
/// calloc through the allocator in force; a count or size of 0 counts as 1.
void *wham_calloc(size_t count, size_t size);
/// realloc through the allocator in force; a size of 0 asks for 1 byte (the
/// block is never freed by this call). NULL: out of memory, ptr still valid.
void *wham_realloc(void *ptr, size_t size);
/// free through the allocator in force; NULL does nothing.
void wham_free(void *ptr);

#ifdef __cplusplus
}
#endif
#endif

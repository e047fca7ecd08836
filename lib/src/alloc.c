#include "wham/alloc.h"

#include <stdlib.h>

static wham_allocator current = {malloc, calloc, realloc, free};

void wham_set_allocator(const wham_allocator *a) {
  if (a && a->malloc_fn && a->calloc_fn && a->realloc_fn && a->free_fn) {
    current = *a;
  } else {
    current.malloc_fn = malloc;
    current.calloc_fn = calloc;
    current.realloc_fn = realloc;
    current.free_fn = free;
  }
}

wham_allocator wham_get_allocator(void) { return current; }

void *wham_malloc(size_t size) { return current.malloc_fn(size ? size : 1); }
void *wham_calloc(size_t count, size_t size) {
  return current.calloc_fn(count ? count : 1, size ? size : 1);
}
void *wham_realloc(void *ptr, size_t size) { return current.realloc_fn(ptr, size ? size : 1); }
void wham_free(void *ptr) {
  if (ptr) current.free_fn(ptr);
}

/* Fuzz target: the YAML scene loader, from bytes in memory. Whatever the
 * input, loading must return a status, fill the error on failure, leave the
 * scene zeroed on failure and never crash, leak or read out of bounds. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "wham/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  wham_scene s;
  wham_error e;
  wham_status st = wham_scene_load_string((const char *)data, size, "fuzz.yaml", &s, &e);
  if (st != WHAM_OK) {
    /* the message must be a terminated string, and the scene untouched */
    if (memchr(e.message, '\0', sizeof e.message) == NULL) abort();
    static const wham_scene zero;
    if (memcmp(&s, &zero, sizeof s) != 0) abort();
  } else if (wham_scene_validate(&s, NULL) != WHAM_OK) {
    abort(); /* a loaded scene is a valid scene */
  }
  return 0;
}

/* Fuzz target: the validated decoder of every wham LCM type. The first byte
 * picks the type (wham_msg_all[byte % WHAM_MSG_NUM_TYPES]), the rest is the
 * buffer. wham_msg_check and wham_msg_decode must agree; a rejected buffer
 * leaves the struct zeroed; an accepted one re-encodes to exactly the same
 * bytes, and those decode again to the same encoding. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "wham_msg.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* room for the largest generated struct, aligned for any of its fields */
typedef union fuzz_msg_storage {
  wham_config_t config;
  wham_contact_t contact;
  wham_subgoal_t subgoal;
  wham_plan_t plan;
  wham_trajectory_t trajectory;
  wham_command_t command;
  wham_state_t state;
  wham_status_t status;
  wham_scene_t scene;
} fuzz_msg_storage;

static int all_zero(const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++)
    if (b[i]) return 0;
  return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  const wham_msg_type *type = wham_msg_all[data[0] % WHAM_MSG_NUM_TYPES];
  const uint8_t *buf = data + 1;
  size_t len = size - 1;
  size_t tsize = wham_msg_type_size(type);
  if (tsize > sizeof(fuzz_msg_storage)) abort();

  size_t where = (size_t)-1;
  wham_status chk = wham_msg_check(type, buf, len, &where);
  fuzz_msg_storage m;
  memset(&m, 0xA5, sizeof m);
  wham_status dec = wham_msg_decode(type, buf, len, &m);
  if (chk != dec) abort();
  if (dec != WHAM_OK) {
    if (dec != WHAM_ERR_PARSE && dec != WHAM_ERR_LIMIT) abort();
    if (where > len) abort();
    if (!all_zero(&m, tsize)) abort();
    wham_msg_release(type, &m); /* a no-op on a zeroed struct */
    return 0;
  }
  if (wham_msg_type_of(buf, len) != type) abort();

  void *enc = NULL;
  size_t enc_len = 0;
  if (wham_msg_encode(type, &m, &enc, &enc_len) != WHAM_OK) abort();
  if (enc_len != len || memcmp(enc, buf, len) != 0) abort();

  fuzz_msg_storage m2;
  if (wham_msg_decode(type, enc, enc_len, &m2) != WHAM_OK) abort();
  void *enc2 = NULL;
  size_t enc2_len = 0;
  if (wham_msg_encode(type, &m2, &enc2, &enc2_len) != WHAM_OK) abort();
  if (enc2_len != enc_len || memcmp(enc2, enc, enc_len) != 0) abort();

  free(enc);
  free(enc2);
  wham_msg_release(type, &m);
  wham_msg_release(type, &m2);
  if (!all_zero(&m, tsize) || !all_zero(&m2, tsize)) abort();
  return 0;
}

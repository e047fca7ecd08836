/* json.h: a small streaming JSON writer for the tools' --json output.
 * Numbers print with %.17g (round-trip exact); NaN and infinities print as
 * null, since JSON has no spelling for them. */
#ifndef WHAM_TOOLS_JSON_H
#define WHAM_TOOLS_JSON_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#define WHAM_JSON_MAX_DEPTH 32

typedef struct wham_json {
  FILE *out;
  int depth;
  bool need_comma[WHAM_JSON_MAX_DEPTH];
  bool after_key;
} wham_json;

void wham_json_init(wham_json *j, FILE *out);
void wham_json_begin_object(wham_json *j);
void wham_json_end_object(wham_json *j);
void wham_json_begin_array(wham_json *j);
void wham_json_end_array(wham_json *j);
/* The key of the next value inside an object. */
void wham_json_key(wham_json *j, const char *key);
void wham_json_number(wham_json *j, double v);
void wham_json_int(wham_json *j, int64_t v);
void wham_json_bool(wham_json *j, bool v);
void wham_json_null(wham_json *j);
void wham_json_string(wham_json *j, const char *s);
/* An array of n numbers. */
void wham_json_numbers(wham_json *j, const double *v, int n);
/* A row-major rows x cols matrix as a list of rows. */
void wham_json_matrix(wham_json *j, const double *m, int rows, int cols);
/* End the current top-level value with a newline and flush. */
void wham_json_finish(wham_json *j);

#endif

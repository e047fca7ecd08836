/* json.h: a minimal streaming JSON writer for the tools' --json output.
 *
 * Values are written in order; commas and nesting are handled by the
 * writer. Strings are escaped per RFC 8259, numbers printed with %.17g
 * (round-trip exact), and non-finite numbers as null. */
#ifndef WHAM_TOOLS_JSON_H
#define WHAM_TOOLS_JSON_H

#include <stdio.h>

#define JSON_MAX_DEPTH 32

typedef struct json_writer {
  FILE *f;
  int depth;
  int count[JSON_MAX_DEPTH]; /* values written at each level */
  int after_key;
} json_writer;

void json_init(json_writer *j, FILE *f);
void json_object_begin(json_writer *j);
void json_object_end(json_writer *j);
void json_array_begin(json_writer *j);
void json_array_end(json_writer *j);
void json_key(json_writer *j, const char *key);
void json_string(json_writer *j, const char *s);
void json_number(json_writer *j, double x);
void json_int(json_writer *j, long long x);
void json_null(json_writer *j);

#endif

/* json.c: the streaming JSON writer of json.h. */
#include "json.h"

#include <math.h>

void json_init(json_writer *j, FILE *f) {
  j->f = f;
  j->depth = 0;
  j->count[0] = 0;
  j->after_key = 0;
}

/* Separator before a value at the current level. */
static void sep(json_writer *j) {
  if (j->after_key) {
    j->after_key = 0;
    return;
  }
  if (j->count[j->depth]++ > 0) fputc(',', j->f);
}

static void open_level(json_writer *j, char c) {
  sep(j);
  fputc(c, j->f);
  if (j->depth + 1 < JSON_MAX_DEPTH) j->depth++;
  j->count[j->depth] = 0;
}

static void close_level(json_writer *j, char c) {
  fputc(c, j->f);
  if (j->depth > 0) j->depth--;
}

void json_object_begin(json_writer *j) { open_level(j, '{'); }
void json_object_end(json_writer *j) { close_level(j, '}'); }
void json_array_begin(json_writer *j) { open_level(j, '['); }
void json_array_end(json_writer *j) { close_level(j, ']'); }

static void put_string(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    switch (*p) {
      case '"': fputs("\\\"", f); break;
      case '\\': fputs("\\\\", f); break;
      case '\b': fputs("\\b", f); break;
      case '\f': fputs("\\f", f); break;
      case '\n': fputs("\\n", f); break;
      case '\r': fputs("\\r", f); break;
      case '\t': fputs("\\t", f); break;
      default:
        if (*p < 0x20) fprintf(f, "\\u%04x", *p);
        else fputc(*p, f);
    }
  }
  fputc('"', f);
}

void json_key(json_writer *j, const char *key) {
  sep(j);
  put_string(j->f, key);
  fputc(':', j->f);
  j->after_key = 1;
}

void json_string(json_writer *j, const char *s) {
  sep(j);
  put_string(j->f, s ? s : "");
}

void json_number(json_writer *j, double x) {
  sep(j);
  if (isfinite(x)) fprintf(j->f, "%.17g", x);
  else fputs("null", j->f);
}

void json_int(json_writer *j, long long x) {
  sep(j);
  fprintf(j->f, "%lld", x);
}

void json_null(json_writer *j) {
  sep(j);
  fputs("null", j->f);
}

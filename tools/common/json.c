#include "json.h"

#include <math.h>

void wham_json_init(wham_json *j, FILE *out) {
  j->out = out;
  j->depth = 0;
  j->need_comma[0] = false;
  j->after_key = false;
}

/* Separator before a value or a key. */
static void sep(wham_json *j) {
  if (j->after_key) {
    j->after_key = false;
    return;
  }
  if (j->need_comma[j->depth]) fputc(',', j->out);
  j->need_comma[j->depth] = true;
}

static void json_open(wham_json *j, char c) {
  sep(j);
  fputc(c, j->out);
  if (j->depth + 1 < WHAM_JSON_MAX_DEPTH) j->depth++;
  j->need_comma[j->depth] = false;
}

static void json_close(wham_json *j, char c) {
  fputc(c, j->out);
  if (j->depth > 0) j->depth--;
}

void wham_json_begin_object(wham_json *j) { json_open(j, '{'); }
void wham_json_end_object(wham_json *j) { json_close(j, '}'); }
void wham_json_begin_array(wham_json *j) { json_open(j, '['); }
void wham_json_end_array(wham_json *j) { json_close(j, ']'); }

static void put_string(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    switch (*p) {
      case '"': fputs("\\\"", f); break;
      case '\\': fputs("\\\\", f); break;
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

void wham_json_key(wham_json *j, const char *key) {
  sep(j);
  put_string(j->out, key);
  fputc(':', j->out);
  j->after_key = true;
}

void wham_json_number(wham_json *j, double v) {
  sep(j);
  if (isfinite(v)) fprintf(j->out, "%.17g", v);
  else fputs("null", j->out);
}

void wham_json_int(wham_json *j, int64_t v) {
  sep(j);
  fprintf(j->out, "%lld", (long long)v);
}

void wham_json_bool(wham_json *j, bool v) {
  sep(j);
  fputs(v ? "true" : "false", j->out);
}

void wham_json_null(wham_json *j) {
  sep(j);
  fputs("null", j->out);
}

void wham_json_string(wham_json *j, const char *s) {
  sep(j);
  put_string(j->out, s ? s : "");
}

void wham_json_numbers(wham_json *j, const double *v, int n) {
  wham_json_begin_array(j);
  for (int i = 0; i < n; i++) wham_json_number(j, v[i]);
  wham_json_end_array(j);
}

void wham_json_matrix(wham_json *j, const double *m, int rows, int cols) {
  wham_json_begin_array(j);
  for (int r = 0; r < rows; r++) wham_json_numbers(j, m + (size_t)r * cols, cols);
  wham_json_end_array(j);
}

void wham_json_finish(wham_json *j) {
  fputc('\n', j->out);
  fflush(j->out);
  j->need_comma[0] = false;
}

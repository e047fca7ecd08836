#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bool wham_cli_parse_double(const char *text, double *out) {
  if (!text || !*text) return false;
  char *end = NULL;
  errno = 0;
  double v = strtod(text, &end);
  if (errno || end == text || *end || !isfinite(v)) return false;
  *out = v;
  return true;
}

bool wham_cli_parse_int(const char *text, long long min, long long max, long long *out) {
  if (!text || !*text) return false;
  char *end = NULL;
  errno = 0;
  long long v = strtoll(text, &end, 10);
  if (errno || end == text || *end || v < min || v > max) return false;
  *out = v;
  return true;
}

bool wham_cli_parse_numbers(const char *text, double *out, int n) {
  if (!text) return false;
  const char *p = text;
  for (int i = 0; i < n; i++) {
    char buf[64];
    const char *comma = strchr(p, ',');
    size_t len = comma ? (size_t)(comma - p) : strlen(p);
    if (len == 0 || len >= sizeof buf) return false;
    memcpy(buf, p, len);
    buf[len] = '\0';
    if (!wham_cli_parse_double(buf, &out[i])) return false;
    if (i + 1 < n) {
      if (!comma) return false;
      p = comma + 1;
    } else if (comma) {
      return false;
    }
  }
  return true;
}

void wham_cli_print_error(const char *tool, const wham_error *err) {
  if (err->line > 0)
    fprintf(stderr, "%s: %s:%d: %s\n", tool, err->file, err->line, err->message);
  else
    fprintf(stderr, "%s: %s: %s\n", tool, err->file, err->message);
}

int wham_cli_scene_arg(const char *tool, const char *arg, const char **scene, void (*usage)(FILE *)) {
  if (arg[0] == '-' && arg[1]) {
    fprintf(stderr, "%s: unknown or incomplete option '%s'\n", tool, arg);
    if (usage) usage(stderr);
    return WHAM_EXIT_BAD_INPUT;
  }
  if (*scene) {
    fprintf(stderr, "%s: more than one scene given ('%s')\n", tool, arg);
    return WHAM_EXIT_BAD_INPUT;
  }
  *scene = arg;
  return 0;
}

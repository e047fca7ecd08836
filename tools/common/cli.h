/* cli.h: small helpers shared by the tools' command lines. */
#ifndef WHAM_TOOLS_CLI_H
#define WHAM_TOOLS_CLI_H

#include <stdbool.h>

#include "wham/scene.h"

/* Exit codes of every wham tool. */
enum { WHAM_EXIT_OK = 0, WHAM_EXIT_FAILED = 1, WHAM_EXIT_BAD_INPUT = 2 };

/* Parse exactly n comma-separated finite numbers; false on anything else. */
bool wham_cli_parse_numbers(const char *text, double *out, int n);

/* Parse a finite double / a non-negative integer. */
bool wham_cli_parse_double(const char *text, double *out);
bool wham_cli_parse_int(const char *text, long long min, long long max, long long *out);

/* Print a scene loading error as "FILE:LINE: message" (the usual compiler
 * form, so editors jump to it) on stderr, prefixed with the tool's name. */
void wham_cli_print_error(const char *tool, const wham_error *err);

#endif

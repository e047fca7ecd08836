/* cli.h: small helpers shared by the tools' command lines. */
#ifndef WHAM_TOOLS_CLI_H
#define WHAM_TOOLS_CLI_H

#include <stdbool.h>
#include <stdio.h>

#include "wham/scene.h"

/* Exit codes of every wham tool. */
enum { WHAM_EXIT_OK = 0, WHAM_EXIT_FAILED = 1, WHAM_EXIT_BAD_INPUT = 2 };

/* Parse exactly n comma-separated finite numbers; false on anything else. */
bool wham_cli_parse_numbers(const char *text, double *out, int n);

/* Parse a finite double / a non-negative integer. */
bool wham_cli_parse_double(const char *text, double *out);
bool wham_cli_parse_int(const char *text, long long min, long long max, long long *out);

/* The end of a tool's argument loop, for an argument no option claimed: an
 * unknown or incomplete option (message, then usage(stderr)), the scene path
 * (stored in *scene), or a second scene (message). Returns 0 when arg was
 * taken as the scene, WHAM_EXIT_BAD_INPUT otherwise. */
int wham_cli_scene_arg(const char *tool, const char *arg, const char **scene, void (*usage)(FILE *));

/* Print a scene loading error as "FILE:LINE: message" (the usual compiler
 * form, so editors jump to it) on stderr, prefixed with the tool's name. */
void wham_cli_print_error(const char *tool, const wham_error *err);

#endif

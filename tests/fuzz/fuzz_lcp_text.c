/* Fuzz target: the reader of wham's LCP text format (see fuzz_lcp.h). */
#define FUZZ_LCP_NAME "fuzz.lcp"
#include "fuzz_lcp.h"

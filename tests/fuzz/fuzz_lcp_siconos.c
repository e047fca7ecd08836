/* Fuzz target: the reader of Siconos numerics' LCP and MLCP .dat files (see fuzz_lcp.h). */
#define FUZZ_LCP_NAME "fuzz.dat"
#include "fuzz_lcp.h"

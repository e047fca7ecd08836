/* simtool.h: what wham-sim runs and prints, callable from tests. */
#ifndef WHAM_TOOLS_SIMTOOL_H
#define WHAM_TOOLS_SIMTOOL_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

typedef struct simtool_args {
  const char *scene_path;
  double duration;      /* simulated time [s], > 0 */
  bool have_torques;    /* --torques given; else the holding torques at the start */
  double torques[2];    /* constant joint torques, left and right [N m] */
  bool mu_random;       /* --mu random */
  bool have_mu;         /* --mu MU given */
  double mu;            /* the fixed coefficient */
  bool have_seed;       /* --seed given; else the scene's planner.seed */
  uint64_t seed;
  bool json;            /* one JSON object per sample on out */
  double sample;        /* time between JSON samples [s], > 0 */
} simtool_args;

/* The defaults: 1 s, samples every 10 ms, everything else from the scene. */
simtool_args simtool_args_default(void);

/* Load the scene, run the plant with constant torques, print. Returns a
 * tool exit code: 0 ok, 1 the simulation failed, 2 bad input. */
int simtool_run(const simtool_args *a, FILE *out, FILE *err);

#endif

/* inspect.h: what wham-inspect computes and prints, callable from tests. */
#ifndef WHAM_TOOLS_INSPECT_H
#define WHAM_TOOLS_INSPECT_H

#include <stdbool.h>
#include <stdio.h>

#include "wham/scene.h"

typedef struct inspect_args {
  const char *scene_path;
  bool have_config;     /* --config given */
  double config[5];     /* x, y, phi of the object's file frame, theta_left, theta_right */
  bool json;
  double margin;        /* contact margin [m] */
  int vel_finger;       /* -1: no statics; WHAM_LEFT / WHAM_RIGHT: --vel-finger */
  bool have_joint_speed;
  double joint_speed;   /* --joint-speed [rad/s]; default the scene's planner.joint_speed */
} inspect_args;

/* Load, find contacts, print. Returns a tool exit code (0, 1 or 2). */
int inspect_run(const inspect_args *a, FILE *out, FILE *err);

#endif

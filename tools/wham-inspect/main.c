/* wham-inspect: load a scene and print its bodies, contacts and the
 * matrices G_n, G_t, J_n, J_t at the initial or a given configuration. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "inspect.h"
#include "wham/scene.h"

static void usage(FILE *f) {
  fputs("usage: wham-inspect SCENE [--config x,y,phi,theta_left,theta_right] [--margin M]\n"
        "                    [--vel-finger left|right [--joint-speed W]] [--json]\n"
        "  Loads SCENE (YAML) and prints the bodies, the contacts and the matrices\n"
        "  Gn, Gt (3 x n) and Jn, Jt (n x 2) of eqs. (1)-(2) at the scene's initial\n"
        "  configuration, or at --config (object pose of the polygon's frame [m, rad],\n"
        "  joint angles [rad]). --margin sets the contact distance [m] (default 1e-6).\n"
        "  --vel-finger adds the quasi-static model with that finger velocity-controlled\n"
        "  at W rad/s (default the scene's planner.joint_speed): the object and torque\n"
        "  finger velocities (eq. 4), each contact's sliding velocity (eq. 2), and the\n"
        "  applicable torque ranges T(mu_min), T(mu_max), their intersection (eq. 8) and\n"
        "  the range robust to per-contact friction.\n"
        "  --json prints one JSON object. Exit 0 ok, 2 bad input.\n", f);
}

int main(int argc, char **argv) {
  inspect_args a = {0};
  a.vel_finger = -1;
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    if (!strcmp(arg, "--help") || !strcmp(arg, "-h")) {
      usage(stdout);
      return WHAM_EXIT_OK;
    } else if (!strcmp(arg, "--json")) {
      a.json = true;
    } else if (!strcmp(arg, "--config") && i + 1 < argc) {
      if (!wham_cli_parse_numbers(argv[++i], a.config, 5)) {
        fprintf(stderr, "wham-inspect: --config wants five numbers x,y,phi,theta_left,theta_right, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.have_config = true;
    } else if (!strcmp(arg, "--vel-finger") && i + 1 < argc) {
      i++;
      if (!strcmp(argv[i], "left")) a.vel_finger = WHAM_LEFT;
      else if (!strcmp(argv[i], "right")) a.vel_finger = WHAM_RIGHT;
      else {
        fprintf(stderr, "wham-inspect: --vel-finger wants left or right, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
    } else if (!strcmp(arg, "--joint-speed") && i + 1 < argc) {
      if (!wham_cli_parse_double(argv[++i], &a.joint_speed)) {
        fprintf(stderr, "wham-inspect: --joint-speed wants a number of rad/s, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.have_joint_speed = true;
    } else if (!strcmp(arg, "--margin") && i + 1 < argc) {
      if (!wham_cli_parse_double(argv[++i], &a.margin) || a.margin <= 0.0) {
        fprintf(stderr, "wham-inspect: --margin wants a positive number of metres, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
    } else {
      int rc = wham_cli_scene_arg("wham-inspect", arg, &a.scene_path, usage);
      if (rc) return rc;
    }
  }
  if (!a.scene_path) {
    usage(stderr);
    return WHAM_EXIT_BAD_INPUT;
  }
  return inspect_run(&a, stdout, stderr);
}

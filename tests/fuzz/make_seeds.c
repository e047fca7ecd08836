/* make_seeds: writes the seed inputs of the msg and log fuzz targets from a
 * real run of the paper scene (Phase 1, Phase 2, a few plant ticks), so the
 * fuzzers start from well-formed encodings of every type:
 *   DIR/msg/seed_<type>   one byte (the type's index in wham_msg_all) and
 *                         an encoded message of that type;
 *   DIR/log/seed_run  a short log as wham-logger writes it: the scene,
 *                         the plan, the first samples of the trajectory, the
 *                         plant's status, states and commands, the end of run
 *                         (written by run_log_write, tests/run_log.h).
 * usage: make_seeds SCENE DIR [TICKS] (TICKS default 12). Exit 0, 1 on a
 * failure. The files in tests/fuzz/corpus/{msg,log} were made with it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "run_log.h"
#include "wham_msg.h"

#define TRAJ_SAMPLES 40 /* the seed log's trajectory: its first samples */

static const char *out_dir;
static int written[WHAM_MSG_NUM_TYPES];

static void die(const char *what) {
  fprintf(stderr, "make_seeds: %s\n", what);
  exit(1);
}

static int type_index(const wham_msg_type *t) {
  for (int i = 0; i < WHAM_MSG_NUM_TYPES; i++)
    if (wham_msg_all[i] == t) return i;
  die("unknown type");
  return -1;
}

/* The first message of each type also becomes a msg seed. */
static void seed(const wham_msg_type *type, const void *msg) {
  int i = type_index(type);
  if (written[i]) return;
  void *buf;
  size_t len;
  if (wham_msg_encode(type, msg, &buf, &len) != WHAM_OK) die("cannot encode a message");
  char path[1024];
  const char *name = wham_msg_type_name(type); /* "wham.x_t" */
  const char *dot = strchr(name, '.');
  snprintf(path, sizeof path, "%s/msg/seed_%s", out_dir, dot ? dot + 1 : name);
  FILE *f = fopen(path, "wb");
  unsigned char b = (unsigned char)i;
  if (!f || fwrite(&b, 1, 1, f) != 1 || fwrite(buf, 1, len, f) != len || fclose(f) != 0) die(path);
  free(buf);
  written[i] = 1;
}

/* Every message of the log is a seed of its type when it is the first of
 * it, but for the states: the first with contacts, which covers more of the
 * decoder. The plan also gives its last subgoal and that one's configuration,
 * a state its first contact. */
static void seed_hook(void *ctx, const wham_msg_type *type, const void *msg) {
  (void)ctx;
  if (type == &wham_msg_plan) {
    const wham_plan_t *pm = msg;
    if (pm->num_subgoals > 0) {
      seed(&wham_msg_subgoal, &pm->subgoals[pm->num_subgoals - 1]);
      seed(&wham_msg_config, &pm->subgoals[pm->num_subgoals - 1].config);
    }
  } else if (type == &wham_msg_state) {
    const wham_state_t *sm = msg;
    if (sm->num_contacts == 0) return;
    seed(&wham_msg_contact, &sm->contacts[0]);
  }
  seed(type, msg);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: make_seeds SCENE DIR [TICKS]\n");
    return 2;
  }
  const char *scene_path = argv[1];
  out_dir = argv[2];
  int ticks = argc > 3 ? atoi(argv[3]) : 12;
  char path[1024];
  mkdir(out_dir, 0777);
  snprintf(path, sizeof path, "%s/msg", out_dir);
  mkdir(path, 0777);
  snprintf(path, sizeof path, "%s/log", out_dir);
  mkdir(path, 0777);

  snprintf(path, sizeof path, "%s/log/seed_run", out_dir);
  /* a fixed planning time, so that the same scene gives the same bytes;
   * every event a millisecond of its own */
  run_log_options o = {.plan_ms = 1.0, .max_samples = TRAJ_SAMPLES, .ticks = ticks, .event_us = 1000,
                       .end_sender = "wham-trajectory", .hook = seed_hook};
  run_log_report r;
  char err[1024];
  if (run_log_write(scene_path, path, &o, &r, err, sizeof err) != 0) die(err);
  if (r.failed) die(r.failed);
  for (int i = 0; i < WHAM_MSG_NUM_TYPES; i++)
    if (!written[i]) die("a type has no seed");
  printf("make_seeds: %d message seeds and a log of %d ticks in %s\n", WHAM_MSG_NUM_TYPES, ticks, out_dir);
  return 0;
}

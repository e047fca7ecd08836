/* replay_internal.h: the collection's fields, shared by the replay_*.c files. */
#ifndef WHAM_REPLAY_INTERNAL_H
#define WHAM_REPLAY_INTERNAL_H

#include "replay.h"
#include "wham_msg.h"

struct wham_replay {
  bool has_scene;              /* a scene_t was taken */
  bool scene_loaded;           /* its text loaded into scene */
  char scene_name[128];
  char scene_path[512];
  wham_scene scene;
  wham_error scene_err;
  bool has_plan;               /* plan holds the first plan_t (owned) */
  wham_plan_t plan;
  bool has_traj;               /* traj holds the first trajectory_t (owned) */
  wham_trajectory_t traj;
  wham_replay_command *commands;
  int n_commands, cap_commands;
  wham_replay_state *states;
  int n_states, cap_states;
  wham_draw_contact *contacts; /* the states' contacts, one after another */
  int n_contacts, cap_contacts;
  wham_replay_plant_setting plant;
  bool end_of_run;
  char ended_by[64];
  char end_message[256];
  int64_t channel_events[WHAM_REPLAY_N_CHANNELS];
  int64_t undecodable[WHAM_REPLAY_N_CHANNELS];
  int64_t unknown_wham_events; /* WHAM_ channels that are not the six above */
  int64_t other_events;
};

#endif

/* replay.c: collecting the messages of a run, from an LCM log file or live. */
#include "replay.h"

#include <errno.h>
#include <lcm/eventlog.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "replay_internal.h"
#include "wham_channels.h"
#include "wham_msg.h"
#include "wham_node.h"

static const char *const channel_names[WHAM_REPLAY_N_CHANNELS] = {
    WHAM_CHANNEL_SCENE,   WHAM_CHANNEL_PLAN,  WHAM_CHANNEL_TRAJECTORY,
    WHAM_CHANNEL_COMMAND, WHAM_CHANNEL_STATE, WHAM_CHANNEL_STATUS};

static const wham_msg_type *channel_type(int c) {
  switch (c) {
  case WHAM_REPLAY_CH_SCENE: return &wham_msg_scene;
  case WHAM_REPLAY_CH_PLAN: return &wham_msg_plan;
  case WHAM_REPLAY_CH_TRAJECTORY: return &wham_msg_trajectory;
  case WHAM_REPLAY_CH_COMMAND: return &wham_msg_command;
  case WHAM_REPLAY_CH_STATE: return &wham_msg_state;
  default: return &wham_msg_status;
  }
}

const char *wham_replay_channel_name(int c) {
  return c >= 0 && c < WHAM_REPLAY_N_CHANNELS ? channel_names[c] : NULL;
}

wham_replay *wham_replay_create(void) { return calloc(1, sizeof(wham_replay)); }

void wham_replay_destroy(wham_replay *r) {
  if (!r) return;
  if (r->has_plan) wham_msg_release(&wham_msg_plan, &r->plan);
  if (r->has_traj) wham_msg_release(&wham_msg_trajectory, &r->traj);
  free(r->commands);
  free(r->states);
  free(r->contacts);
  free(r);
}

/* Grow an array of elements of size sz so that it holds one more. */
static bool grow(void **arr, int *cap, int n, size_t sz) {
  if (n < *cap) return true;
  int nc = *cap ? *cap * 2 : 256;
  void *p = realloc(*arr, (size_t)nc * sz);
  if (!p) return false;
  *arr = p;
  *cap = nc;
  return true;
}

static void copy_str(char *dst, size_t size, const char *src) {
  snprintf(dst, size, "%s", src ? src : "");
}

static wham_status take_scene(wham_replay *r, const wham_scene_t *m) {
  r->has_scene = true;
  copy_str(r->scene_name, sizeof r->scene_name, m->name);
  copy_str(r->scene_path, sizeof r->scene_path, m->path);
  const char *label = m->path && m->path[0] ? m->path : "WHAM_SCENE";
  r->scene_loaded = wham_scene_load_string(m->yaml, strlen(m->yaml), label, &r->scene,
                                           &r->scene_err) == WHAM_OK;
  return WHAM_OK;
}

static wham_status take_command(wham_replay *r, const wham_command_t *m) {
  if (!grow((void **)&r->commands, &r->cap_commands, r->n_commands, sizeof *r->commands))
    return WHAM_ERR_NO_MEMORY;
  wham_replay_command *c = &r->commands[r->n_commands++];
  c->tick = m->tick;
  c->tau[0] = m->tau[0];
  c->tau[1] = m->tau[1];
  c->mode = m->mode;
  c->vel_finger = m->vel_finger;
  return WHAM_OK;
}

static wham_status take_state(wham_replay *r, const wham_state_t *m) {
  if (!grow((void **)&r->states, &r->cap_states, r->n_states, sizeof *r->states))
    return WHAM_ERR_NO_MEMORY;
  if (r->n_contacts + m->num_contacts > r->cap_contacts) {
    int nc = r->cap_contacts ? r->cap_contacts : 1024;
    while (nc < r->n_contacts + m->num_contacts) nc *= 2;
    void *p = realloc(r->contacts, (size_t)nc * sizeof *r->contacts);
    if (!p) return WHAM_ERR_NO_MEMORY;
    r->contacts = p;
    r->cap_contacts = nc;
  }
  wham_replay_state *s = &r->states[r->n_states++];
  s->tick = m->tick;
  s->t = m->t;
  s->q.x = m->q.x;
  s->q.y = m->q.y;
  s->q.phi = m->q.phi;
  s->q.theta[0] = m->q.theta[0];
  s->q.theta[1] = m->q.theta[1];
  for (int i = 0; i < 3; i++) s->x_dot[i] = m->qd_object[i];
  s->theta_dot[0] = m->theta_dot[0];
  s->theta_dot[1] = m->theta_dot[1];
  s->last_command_tick = m->last_command_tick;
  s->ignored[0] = m->ignored_wrong_tick;
  s->ignored[1] = m->ignored_stale;
  s->ignored[2] = m->ignored_undecodable;
  s->first_contact = r->n_contacts;
  s->n_contacts = m->num_contacts;
  for (int i = 0; i < m->num_contacts; i++) {
    wham_draw_contact *d = &r->contacts[r->n_contacts++];
    d->point = (wham_vec2){m->contacts[i].point[0], m->contacts[i].point[1]};
    d->normal = (wham_vec2){m->contacts[i].normal[0], m->contacts[i].normal[1]};
    int b = m->contacts[i].body;
    d->body = b == WHAM_CONTACT_T_BODY_LEFT    ? WHAM_BODY_LEFT
              : b == WHAM_CONTACT_T_BODY_RIGHT ? WHAM_BODY_RIGHT
                                               : WHAM_BODY_PALM;
  }
  return WHAM_OK;
}

static void take_status(wham_replay *r, const wham_status_t *m) {
  if (!r->plant.known) {
    wham_replay_plant_setting p;
    if (wham_replay_parse_plant_setting(m->message, &p)) {
      copy_str(p.process, sizeof p.process, m->process);
      r->plant = p;
    }
  }
  if (m->end_of_run && !r->end_of_run) {
    r->end_of_run = true;
    copy_str(r->ended_by, sizeof r->ended_by, m->process);
    copy_str(r->end_message, sizeof r->end_message, m->message);
  }
}

wham_status wham_replay_add(wham_replay *r, const char *channel, const void *data, size_t len) {
  if (!r || !channel || (!data && len)) return WHAM_ERR_INVALID_ARG;
  int c = -1;
  for (int i = 0; i < WHAM_REPLAY_N_CHANNELS; i++)
    if (!strcmp(channel, channel_names[i])) c = i;
  if (c < 0) {
    if (!strncmp(channel, "WHAM_", 5))
      r->unknown_wham_events++;
    else
      r->other_events++;
    return WHAM_OK;
  }
  r->channel_events[c]++;
  const wham_msg_type *type = channel_type(c);
  /* the largest generated struct is small; decode into aligned storage */
  union {
    wham_scene_t scene;
    wham_plan_t plan;
    wham_trajectory_t traj;
    wham_command_t command;
    wham_state_t state;
    wham_status_t status;
  } m;
  if (!data || wham_msg_decode(type, data, len, &m) != WHAM_OK) {
    r->undecodable[c]++;
    return WHAM_OK;
  }
  wham_status st = WHAM_OK;
  switch (c) {
  case WHAM_REPLAY_CH_SCENE:
    if (!r->has_scene) st = take_scene(r, &m.scene);
    wham_msg_release(type, &m);
    break;
  case WHAM_REPLAY_CH_PLAN:
    if (!r->has_plan) {
      r->plan = m.plan; /* keeps the decoded arrays */
      r->has_plan = true;
    } else {
      wham_msg_release(type, &m);
    }
    break;
  case WHAM_REPLAY_CH_TRAJECTORY:
    if (!r->has_traj) {
      r->traj = m.traj;
      r->has_traj = true;
    } else {
      wham_msg_release(type, &m);
    }
    break;
  case WHAM_REPLAY_CH_COMMAND:
    st = take_command(r, &m.command);
    wham_msg_release(type, &m);
    break;
  case WHAM_REPLAY_CH_STATE:
    st = take_state(r, &m.state);
    wham_msg_release(type, &m);
    break;
  default:
    take_status(r, &m.status);
    wham_msg_release(type, &m);
    break;
  }
  return st;
}

wham_status wham_replay_read_file(wham_replay *r, const char *path, wham_replay_read_report *rep,
                                  char *err, size_t err_size) {
  wham_replay_read_report local;
  if (!rep) rep = &local;
  memset(rep, 0, sizeof *rep);
  if (err && err_size) err[0] = '\0';
  if (!r || !path) return WHAM_ERR_INVALID_ARG;
  FILE *probe = fopen(path, "rb");
  if (!probe) {
    if (err) snprintf(err, err_size, "%s: %s", path, strerror(errno));
    return WHAM_ERR_IO;
  }
  if (fseeko(probe, 0, SEEK_END) == 0) rep->bytes = (int64_t)ftello(probe);
  fclose(probe);
  lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
  if (!log) {
    if (err) snprintf(err, err_size, "%s: cannot be opened as an LCM log", path);
    return WHAM_ERR_IO;
  }
  wham_status st = WHAM_OK;
  lcm_eventlog_event_t *ev;
  int64_t prev_num = -1;
  while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
    if (rep->events > 0 && ev->eventnum > prev_num) {
      /* the gap of event numbers, which need not fit an int64 (saturating) */
      uint64_t gap = (uint64_t)ev->eventnum - (uint64_t)prev_num - 1u;
      uint64_t room = (uint64_t)(INT64_MAX - rep->skipped_events);
      rep->skipped_events = gap >= room ? INT64_MAX : rep->skipped_events + (int64_t)gap;
    }
    prev_num = ev->eventnum;
    rep->events++;
    rep->good_bytes = (int64_t)ftello(log->f);
    st = wham_replay_add(r, ev->channel ? ev->channel : "", ev->data,
                         ev->datalen > 0 ? (size_t)ev->datalen : 0);
    lcm_eventlog_free_event(ev);
    if (st != WHAM_OK) break;
  }
  lcm_eventlog_destroy(log);
  rep->truncated = st == WHAM_OK && rep->good_bytes < rep->bytes;
  return st;
}

typedef struct listen_ctx {
  wham_replay *r;
  wham_status st;
} listen_ctx;

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  listen_ctx *ctx = user;
  if (ctx->st != WHAM_OK) return;
  ctx->st = wham_replay_add(ctx->r, channel, rbuf->data, rbuf->data_size);
}

wham_status wham_replay_listen(wham_replay *r, lcm_t *lcm, double timeout_s,
                               void (*ready)(void *user), void *user, bool *ended_by_eor) {
  if (ended_by_eor) *ended_by_eor = false;
  if (!r || !lcm || !(timeout_s >= 0)) return WHAM_ERR_INVALID_ARG;
  listen_ctx ctx = {r, WHAM_OK};
  lcm_subscription_t *sub = lcm_subscribe(lcm, ".*", on_message, &ctx);
  if (!sub) return WHAM_ERR_IO;
  /* a whole run's ticks may arrive faster than they are handled */
  lcm_subscription_set_queue_capacity(sub, 1 << 20);
  if (ready) ready(user);
  double t_end = wham_node_monotonic_s() + timeout_s;
  wham_status st = WHAM_OK;
  while (ctx.st == WHAM_OK && !r->end_of_run) {
    int wait_ms = -1;
    if (timeout_s > 0) {
      double left = t_end - wham_node_monotonic_s();
      if (left <= 0) break;
      wait_ms = (int)ceil(left * 1000.0);
    }
    wham_node_event e = wham_node_handle(lcm, wait_ms);
    if (e == WHAM_NODE_STOP) break;
    if (e == WHAM_NODE_ERROR) {
      st = WHAM_ERR_IO;
      break;
    }
  }
  if (st == WHAM_OK && ctx.st == WHAM_OK && wham_node_drain(lcm) < 0) st = WHAM_ERR_IO;
  lcm_unsubscribe(lcm, sub);
  if (ended_by_eor) *ended_by_eor = r->end_of_run;
  return st != WHAM_OK ? st : ctx.st;
}

int64_t wham_replay_wham_events(const wham_replay *r) {
  if (!r) return 0;
  int64_t n = r->unknown_wham_events;
  for (int c = 0; c < WHAM_REPLAY_N_CHANNELS; c++) n += r->channel_events[c];
  return n;
}

int64_t wham_replay_other_events(const wham_replay *r) { return r ? r->other_events : 0; }

int64_t wham_replay_channel_events(const wham_replay *r, int c) {
  return r && c >= 0 && c < WHAM_REPLAY_N_CHANNELS ? r->channel_events[c] : 0;
}

int64_t wham_replay_undecodable(const wham_replay *r, int c) {
  return r && c >= 0 && c < WHAM_REPLAY_N_CHANNELS ? r->undecodable[c] : 0;
}

const wham_scene *wham_replay_scene(const wham_replay *r, wham_error *err) {
  if (!r) return NULL;
  if (err) {
    if (r->has_scene && !r->scene_loaded)
      *err = r->scene_err;
    else
      memset(err, 0, sizeof *err);
  }
  return r->has_scene && r->scene_loaded ? &r->scene : NULL;
}

const wham_replay_command *wham_replay_commands(const wham_replay *r, int *n) {
  if (n) *n = r ? r->n_commands : 0;
  return r ? r->commands : NULL;
}

const wham_replay_state *wham_replay_states(const wham_replay *r, int *n) {
  if (n) *n = r ? r->n_states : 0;
  return r ? r->states : NULL;
}

wham_replay_plant_setting wham_replay_plant(const wham_replay *r) {
  wham_replay_plant_setting p;
  memset(&p, 0, sizeof p);
  if (r) p = r->plant;
  return p;
}

bool wham_replay_parse_plant_setting(const char *message, wham_replay_plant_setting *out) {
  wham_replay_plant_setting p;
  memset(&p, 0, sizeof p);
  if (!message) return false;
  bool mu = false, random = false;
  const char *s = message;
  while (*s) {
    while (*s == ' ' || *s == ',' || *s == ';') s++;
    const char *e = s;
    while (*e && *e != ' ' && *e != ',' && *e != ';') e++;
    char word[64];
    size_t n = (size_t)(e - s);
    if (n > 0 && n < sizeof word) {
      memcpy(word, s, n);
      word[n] = '\0';
      double v;
      int64_t k;
      if (!strncmp(word, "mu=", 3) && wham_node_parse_double(word + 3, &v) && v >= 0) {
        mu = true;
        p.mu = v;
      } else if (!strncmp(word, "dt=", 3) && wham_node_parse_double(word + 3, &v) && v > 0) {
        p.has_dt = true;
        p.dt = v;
      } else if (!strcmp(word, "friction=random")) {
        random = true;
      } else if (!strncmp(word, "seed=", 5) && wham_node_parse_int64(word + 5, &k) && k >= 0) {
        p.has_seed = true;
        p.seed = (uint64_t)k;
      }
    }
    s = e;
  }
  if (!mu && !random) return false;
  p.known = true;
  p.friction = random ? WHAM_SIM_MU_RANDOM : WHAM_SIM_MU_FIXED;
  if (out) *out = p;
  return true;
}

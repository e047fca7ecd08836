/* plant_node.c: the plant as a process.
 *
 * Lock-step (the default): the plant is at tick k and waits for the command
 * of tick k; that command is applied (one simulator step) and the state of
 * tick k + 1 is published. A command of any other tick is counted and never
 * applied: one whose tick was already applied is stale (or a duplicate), one
 * for a later tick is for the wrong tick. When no command arrives for
 * resend_s the state of tick k is published again, so that a lost command or
 * state costs a delay, never a divergence: the run is the same as over a
 * perfect link.
 *
 * With a pace (--pace S) the plant takes at most one step per S of wall
 * clock: the command of the current tick is held until its time comes (and
 * a copy arriving meanwhile is a duplicate); the run is the same, only
 * slower, as with a plant that computes slowly.
 *
 * Real time (--realtime): every dt of wall clock one step is taken with the
 * latest command received (zero torques before the first), as a real hand
 * holds its last set point. Commands for ticks already passed are stale. */
#include "plant_node.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham/rng.h"
#include "wham_channels.h"
#include "wham_convert.h"
#include "wham_node.h"

plant_node_options plant_node_options_default(const wham_scene *s) {
  plant_node_options o;
  memset(&o, 0, sizeof o);
  o.sim = wham_sim_options_default(s);
  o.realtime = false;
  o.resend_s = 0.05;
  o.drop_commands = 0.0;
  o.drop_seed = 1;
  o.duration = 0.0;
  o.pace_s = 0.0;
  o.idle_timeout_s = 0.0;
  return o;
}

typedef struct plant {
  lcm_t *lcm;
  const plant_node_options *opt;
  wham_sim *sim;
  wham_heartbeat *hb;
  wham_rng drop_rng;
  plant_node_report *rep;
  int64_t last_command_tick;
  double tau[2];        /* realtime: latest command */
  double last_publish;  /* monotonic s */
  double last_step;     /* monotonic s of the last step taken (of the start before the first) */
  bool held;            /* lock-step with a pace: the command of the current tick, waiting for its time */
  double held_tau[2];
  bool stop_end_of_run;
  bool failed;
  char *err;
  size_t err_size;
  /* The plant's friction and step, in every running heartbeat, so that a
   * log says how to re-simulate it (wham-replay --verify reads it). */
  char setting[160];
} plant;

static void publish_state(plant *p) {
  const wham_sim_contact *c = NULL;
  int n = wham_sim_contacts(p->sim, &c);
  wham_contact_t buf[WHAM_MSG_MAX_CONTACTS];
  wham_sim_state st = wham_sim_get_state(p->sim);
  wham_state_t m;
  wham_convert_state_to_msg(&st, c, n, buf, WHAM_MSG_MAX_CONTACTS, &m);
  m.utime = wham_node_now_us();
  m.last_command_tick = p->last_command_tick;
  m.ignored_wrong_tick = p->rep->ignored_wrong_tick;
  m.ignored_stale = p->rep->ignored_stale;
  m.ignored_undecodable = p->rep->ignored_undecodable;
  if (wham_node_publish(p->lcm, WHAM_CHANNEL_STATE, &wham_msg_state, &m) == WHAM_OK) p->rep->states_published++;
  p->last_publish = wham_node_monotonic_s();
}

static bool step(plant *p, const double tau[2]) {
  wham_status st = wham_sim_step(p->sim, tau);
  if (st != WHAM_OK) {
    wham_sim_state s = wham_sim_get_state(p->sim);
    snprintf(p->err, p->err_size, "simulator step at tick %llu (t = %.4f s) failed: %s",
             (unsigned long long)s.tick, s.t, wham_status_str(st));
    p->failed = true;
    return false;
  }
  p->rep->ticks++;
  p->last_step = wham_node_monotonic_s();
  return true;
}

/* Lock-step: apply the command of the current tick and say so. */
static void apply(plant *p, const double tau[2], int64_t tick) {
  if (!step(p, tau)) return;
  p->last_command_tick = tick;
  publish_state(p);
  wham_heartbeat_set(p->hb, WHAM_STATUS_T_STATE_RUNNING, p->rep->ticks, p->setting);
}

static bool duration_reached(const plant *p) {
  return p->opt->duration > 0.0 && wham_sim_get_state(p->sim).t >= p->opt->duration - 1e-9;
}

static void on_command(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  plant *p = user;
  if (p->failed || duration_reached(p)) return;
  if (p->opt->drop_commands > 0.0 && wham_rng_uniform(&p->drop_rng) < p->opt->drop_commands) {
    p->rep->dropped++;
    return;
  }
  wham_command_t cmd;
  if (wham_msg_decode(&wham_msg_command, rbuf->data, rbuf->data_size, &cmd) != WHAM_OK) {
    p->rep->ignored_undecodable++;
    return;
  }
  double tau[2] = {cmd.tau[0], cmd.tau[1]};
  int64_t tick = cmd.tick;
  wham_msg_release(&wham_msg_command, &cmd);
  if (!isfinite(tau[0]) || !isfinite(tau[1])) {
    p->rep->ignored_undecodable++;
    return;
  }
  int64_t now = (int64_t)wham_sim_get_state(p->sim).tick;
  if (tick <= p->last_command_tick) {
    p->rep->ignored_stale++;
    return;
  }
  if (p->opt->realtime) {
    if (tick > now) {
      p->rep->ignored_wrong_tick++;
      return;
    }
    p->tau[0] = tau[0];
    p->tau[1] = tau[1];
    p->last_command_tick = tick;
    return;
  }
  if (tick != now) {
    p->rep->ignored_wrong_tick++;
    return;
  }
  if (p->opt->pace_s > 0.0 && wham_node_monotonic_s() < p->last_step + p->opt->pace_s) {
    /* too early: hold it (a later copy of this tick is then stale) */
    p->held = true;
    p->held_tau[0] = tau[0];
    p->held_tau[1] = tau[1];
    p->last_command_tick = tick;
    return;
  }
  apply(p, tau, tick);
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  plant *p = user;
  wham_status_t s;
  if (wham_msg_decode(&wham_msg_status, rbuf->data, rbuf->data_size, &s) != WHAM_OK) return;
  if (s.end_of_run && strcmp(s.process, "wham-plant") != 0) p->stop_end_of_run = true;
  wham_msg_release(&wham_msg_status, &s);
}

static int ms_until(double deadline) {
  double d = deadline - wham_node_monotonic_s();
  if (d <= 0) return 0;
  return (int)ceil(d * 1e3);
}

wham_status plant_node_run(lcm_t *lcm, const wham_scene *s, const plant_node_options *opt,
                           plant_node_report *rep, char *err, size_t err_size) {
  if (!lcm || !s || !opt || !rep || !err || err_size == 0) return WHAM_ERR_INVALID_ARG;
  memset(rep, 0, sizeof *rep);
  err[0] = '\0';
  if (!(opt->resend_s > 0.0) || !(opt->drop_commands >= 0.0 && opt->drop_commands < 1.0) ||
      !(opt->duration >= 0.0) || !isfinite(opt->duration) || !(opt->pace_s >= 0.0) || !isfinite(opt->pace_s) ||
      !(opt->idle_timeout_s >= 0.0) || !isfinite(opt->idle_timeout_s)) {
    snprintf(err, err_size, "invalid plant options");
    return WHAM_ERR_INVALID_ARG;
  }
  wham_status st = WHAM_OK;
  plant p;
  memset(&p, 0, sizeof p);
  p.lcm = lcm;
  p.opt = opt;
  p.rep = rep;
  p.err = err;
  p.err_size = err_size;
  p.last_command_tick = -1;
  p.drop_rng = wham_rng_make(opt->drop_seed);
  p.sim = wham_sim_create(s, &opt->sim, &st);
  if (!p.sim) {
    snprintf(err, err_size, "cannot create the simulator: %s", wham_status_str(st));
    return st;
  }
  p.hb = wham_heartbeat_create(lcm, "wham-plant", 0.5);
  lcm_subscription_t *sc = lcm_subscribe(lcm, WHAM_CHANNEL_COMMAND, on_command, &p);
  lcm_subscription_t *ss = lcm_subscribe(lcm, WHAM_CHANNEL_STATUS, on_status, &p);
  if (!p.hb || !sc || !ss) {
    snprintf(err, err_size, "cannot set up the heartbeat or subscribe");
    st = WHAM_ERR_IO;
    goto done;
  }
  /* Commands arrive one per tick; a deep queue only matters when this process stalls. */
  lcm_subscription_set_queue_capacity(sc, 1000);
  if (opt->sim.friction == WHAM_SIM_MU_RANDOM)
    snprintf(p.setting, sizeof p.setting, "stepping friction=random seed=%llu dt=%.17g",
             (unsigned long long)opt->sim.seed, opt->sim.dt);
  else
    snprintf(p.setting, sizeof p.setting, "stepping mu=%.17g dt=%.17g", opt->sim.mu, opt->sim.dt);
  wham_heartbeat_set(p.hb, WHAM_STATUS_T_STATE_RUNNING, 0, p.setting);
  publish_state(&p);
  p.last_step = wham_node_monotonic_s();
  double next_step = p.last_step + opt->sim.dt;
  for (;;) {
    if (p.failed) {
      rep->outcome = PLANT_NODE_FAILED;
      break;
    }
    if (opt->idle_timeout_s > 0.0 && !p.held && wham_node_monotonic_s() - p.last_step >= opt->idle_timeout_s) {
      snprintf(err, err_size, "no command for %.1f s at tick %lld", opt->idle_timeout_s, (long long)rep->ticks);
      rep->outcome = PLANT_NODE_IDLE;
      break;
    }
    if (p.stop_end_of_run) {
      rep->outcome = PLANT_NODE_END_OF_RUN;
      break;
    }
    if (duration_reached(&p)) {
      rep->outcome = PLANT_NODE_DURATION;
      break;
    }
    int timeout = wham_heartbeat_due_ms(p.hb);
    int t2 = opt->realtime ? ms_until(next_step)
             : p.held     ? ms_until(p.last_step + opt->pace_s)
                          : ms_until(p.last_publish + opt->resend_s);
    if (t2 < timeout) timeout = t2;
    if (opt->idle_timeout_s > 0.0) {
      int t3 = ms_until(p.last_step + opt->idle_timeout_s);
      if (t3 < timeout) timeout = t3;
    }
    wham_node_event ev = wham_node_handle(lcm, timeout);
    if (ev == WHAM_NODE_STOP) {
      rep->outcome = PLANT_NODE_SIGNAL;
      break;
    }
    if (ev == WHAM_NODE_ERROR) {
      snprintf(err, err_size, "LCM receive failed");
      st = WHAM_ERR_IO;
      break;
    }
    double now = wham_node_monotonic_s();
    if (opt->realtime) {
      /* catch up at most a few steps, then slip (the wall clock wins) */
      int k = 0;
      while (now >= next_step && k < 5 && !p.failed && !duration_reached(&p)) {
        if (step(&p, p.tau)) publish_state(&p);
        next_step += opt->sim.dt;
        k++;
      }
      if (now >= next_step) next_step = now + opt->sim.dt;
      wham_heartbeat_set(p.hb, WHAM_STATUS_T_STATE_RUNNING, rep->ticks, p.setting);
    } else if (p.held) {
      if (now >= p.last_step + opt->pace_s && !duration_reached(&p)) {
        p.held = false;
        apply(&p, p.held_tau, p.last_command_tick);
      }
    } else if (now - p.last_publish >= opt->resend_s) {
      publish_state(&p);
    }
    wham_heartbeat_poll(p.hb);
  }
  rep->final = wham_sim_get_state(p.sim);
  if (st == WHAM_OK) {
    if (rep->outcome == PLANT_NODE_FAILED || rep->outcome == PLANT_NODE_IDLE) {
      wham_heartbeat_set(p.hb, WHAM_STATUS_T_STATE_FAILED, rep->ticks, err);
    } else {
      publish_state(&p); /* the final state, once more for late listeners */
      wham_heartbeat_set(p.hb, WHAM_STATUS_T_STATE_DONE, rep->ticks, NULL);
    }
  }
done:
  if (sc) lcm_unsubscribe(lcm, sc);
  if (ss) lcm_unsubscribe(lcm, ss);
  wham_heartbeat_destroy(p.hb);
  wham_sim_destroy(p.sim);
  return st;
}

/* replay_verify.c: check a log's ticks and messages, and re-simulate its
 * commands through the plant from its initial state. */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "replay.h"
#include "replay_internal.h"

wham_replay_verify_options wham_replay_verify_options_default(void) {
  wham_replay_verify_options o;
  o.tolerance = 1e-9;
  o.max_problems = 8;
  return o;
}

static void problem(wham_replay_verify_report *v, int max_listed, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void problem(wham_replay_verify_report *v, int max_listed, const char *fmt, ...) {
  v->problems++;
  if (v->n_listed >= max_listed || v->n_listed >= 8) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(v->problem[v->n_listed++], sizeof v->problem[0], fmt, ap);
  va_end(ap);
}

/* *acc += the gap b - a - 1 between two int64 values a < b, which need not
 * fit an int64 (a log may hold any tick), saturating at INT64_MAX. */
static void add_gap(int64_t *acc, int64_t a, int64_t b) {
  uint64_t gap = (uint64_t)b - (uint64_t)a - 1u;
  uint64_t room = (uint64_t)(INT64_MAX - *acc);
  *acc = gap >= room ? INT64_MAX : *acc + (int64_t)gap;
}

/* The tick bookkeeping of a sequence of ticks in order of arrival. */
static void count_ticks(const int64_t *ticks, size_t stride_bytes, int n, wham_replay_ticks *t) {
  t->first = t->last = -1;
  t->missing = t->out_of_order = t->repeated = 0;
  const char *p = (const char *)ticks;
  int64_t prev = 0;
  for (int i = 0; i < n; i++, p += stride_bytes) {
    int64_t k = *(const int64_t *)p;
    if (i == 0) {
      t->first = t->last = k;
    } else if (k == prev) {
      t->repeated++;
    } else if (k < prev) {
      t->out_of_order++;
    } else {
      add_gap(&t->missing, prev, k);
    }
    if (k > t->last) t->last = k;
    prev = k;
  }
}

/* The index of the first command for tick k, or -1. The commands are
 * mostly in tick order, so a hint (the index found for the tick before)
 * makes the search linear over a run. */
static int command_for(const wham_replay *r, int64_t k, int *hint) {
  for (int i = *hint; i < r->n_commands; i++)
    if (r->commands[i].tick == k) {
      *hint = i;
      return i;
    }
  for (int i = 0; i < *hint && i < r->n_commands; i++)
    if (r->commands[i].tick == k) return i;
  return -1;
}

/* A state's tick and its index in order of arrival, for sorting. */
typedef struct tick_index {
  int64_t tick;
  int index;
} tick_index;

static int by_tick(const void *a, const void *b) {
  const tick_index *x = a, *y = b;
  if (x->tick != y->tick) return x->tick < y->tick ? -1 : 1;
  return x->index < y->index ? -1 : x->index > y->index;
}

wham_status wham_replay_verify(const wham_replay *r, const wham_replay_verify_options *opt,
                               bool truncated, wham_replay_verify_report *v) {
  if (!r || !v) return WHAM_ERR_INVALID_ARG;
  wham_replay_verify_options o = opt ? *opt : wham_replay_verify_options_default();
  memset(v, 0, sizeof *v);
  v->outcome = WHAM_REPLAY_VERIFY_INCOMPLETE;
  v->max_tick = -1;
  v->start_tick = -1;
  v->tolerance = o.tolerance;
  int ml = o.max_problems;
  bool log_ok = true;

  /* the log itself */
  if (truncated) {
    problem(v, ml, "the log is truncated: its last event is incomplete");
    log_ok = false;
  }
  for (int c = 0; c < WHAM_REPLAY_N_CHANNELS; c++)
    if (r->undecodable[c] > 0) {
      problem(v, ml, "%lld message(s) on %s do not decode", (long long)r->undecodable[c],
              wham_replay_channel_name(c));
      log_ok = false;
    }
  if (r->has_scene && !r->scene_loaded) {
    problem(v, ml, "the logged scene does not load: %s:%d: %s", r->scene_err.file,
            r->scene_err.line, r->scene_err.message);
    log_ok = false;
  }
  count_ticks(r->n_states ? &r->states[0].tick : NULL, sizeof(wham_replay_state), r->n_states,
              &v->state_ticks);
  count_ticks(r->n_commands ? &r->commands[0].tick : NULL, sizeof(wham_replay_command),
              r->n_commands, &v->command_ticks);
  if (v->state_ticks.missing || v->state_ticks.out_of_order) {
    problem(v, ml, "state ticks: %lld missing, %lld out of order", (long long)v->state_ticks.missing,
            (long long)v->state_ticks.out_of_order);
    log_ok = false;
  }
  if (v->command_ticks.missing || v->command_ticks.out_of_order) {
    problem(v, ml, "command ticks: %lld missing, %lld out of order",
            (long long)v->command_ticks.missing, (long long)v->command_ticks.out_of_order);
    log_ok = false;
  }

  /* the re-simulation */
  const wham_scene *scene = wham_replay_scene(r, NULL);
  wham_sim_options so;
  if (scene) {
    so = wham_sim_options_default(scene);
    if (r->plant.known) {
      so.friction = r->plant.friction;
      if (r->plant.friction == WHAM_SIM_MU_FIXED) so.mu = r->plant.mu;
      if (r->plant.has_seed) so.seed = r->plant.seed;
      if (r->plant.has_dt) so.dt = r->plant.dt;
      v->mu_from_log = true;
    }
    v->friction = so.friction;
    v->mu = so.mu;
    v->dt = so.dt;
  }
  if (!scene) {
    problem(v, ml, "no scene to re-simulate in");
  } else if (r->n_states == 0) {
    problem(v, ml, "no states to compare with");
  } else {
    int i0 = 0;
    for (int i = 1; i < r->n_states; i++)
      if (r->states[i].tick < r->states[i0].tick) i0 = i;
    const wham_replay_state *s0 = &r->states[i0];
    v->start_tick = s0->tick;
    wham_status cst;
    wham_sim *sim = wham_sim_create(scene, &so, &cst);
    if (!sim) {
      problem(v, ml, "the plant cannot be made from the scene: %s", wham_status_str(cst));
      if (cst == WHAM_ERR_NO_MEMORY) return cst;
    } else {
      wham_sim_state st = wham_sim_get_state(sim);
      st.t = s0->t;
      st.tick = s0->tick >= 0 ? (uint64_t)s0->tick : 0;
      st.q = s0->q;
      memcpy(st.x_dot, s0->x_dot, sizeof st.x_dot);
      memcpy(st.theta_dot, s0->theta_dot, sizeof st.theta_dot);
      bool ok = wham_sim_set_state(sim, &st) == WHAM_OK;
      if (!ok) problem(v, ml, "the initial state (tick %lld) is not finite", (long long)s0->tick);
      int64_t last_tick = v->state_ticks.last;
      int64_t k = s0->tick;
      int hint = 0;
      /* the logged states in order of tick (a stable order: ties by arrival) */
      tick_index *order = malloc((size_t)r->n_states * sizeof *order);
      if (!order) {
        wham_sim_destroy(sim);
        return WHAM_ERR_NO_MEMORY;
      }
      for (int i = 0; i < r->n_states; i++) order[i] = (tick_index){r->states[i].tick, i};
      qsort(order, (size_t)r->n_states, sizeof *order, by_tick);
      int pos = 0;
      while (pos < r->n_states && order[pos].tick <= k) pos++;
      bool stopped = !ok;
      while (!stopped && k < last_tick) {
        /* the command the plant says it applied on this step (the next
         * state's last_command_tick: k in lock-step, the latest one heard
         * when the plant steps on the wall clock), else the one for tick k */
        int64_t want = k;
        bool told = pos < r->n_states && order[pos].tick == k + 1;
        if (told) want = r->states[order[pos].index].last_command_tick;
        static const double no_torque[2] = {0.0, 0.0};
        const double *tau = no_torque;
        /* zero torques only when a logged state says no command was applied
         * yet; every other step needs a logged command, so that a log with
         * a far-off tick (say a state at -10^18) is not stepped through
         * tick by tick: the steps are bounded by the states and commands */
        if (want >= 0 || !told) {
          int ci = command_for(r, want, &hint);
          if (ci < 0) {
            problem(v, ml, "no command for tick %lld: the re-simulation stops there",
                    (long long)want);
            break;
          }
          tau = r->commands[ci].tau;
        }
        wham_status sst = wham_sim_step(sim, tau);
        if (sst != WHAM_OK) {
          problem(v, ml, "the plant step of tick %lld failed: %s", (long long)k, wham_status_str(sst));
          break;
        }
        v->steps++;
        k++;
        wham_sim_state now = wham_sim_get_state(sim);
        /* every logged state of tick k (repeats included) */
        for (; pos < r->n_states && order[pos].tick == k; pos++) {
          const wham_replay_state *ls = &r->states[order[pos].index];
          double d[5] = {fabs(ls->q.x - now.q.x), fabs(ls->q.y - now.q.y),
                         fabs(ls->q.phi - now.q.phi), fabs(ls->q.theta[0] - now.q.theta[0]),
                         fabs(ls->q.theta[1] - now.q.theta[1])};
          double dmax = 0;
          for (int a = 0; a < 5; a++) {
            if (isnan(d[a])) d[a] = INFINITY;
            if (d[a] > v->max_dev[a]) v->max_dev[a] = d[a];
            if (d[a] > dmax) dmax = d[a];
          }
          double vel[5] = {ls->x_dot[0] - now.x_dot[0], ls->x_dot[1] - now.x_dot[1],
                           ls->x_dot[2] - now.x_dot[2], ls->theta_dot[0] - now.theta_dot[0],
                           ls->theta_dot[1] - now.theta_dot[1]};
          for (int a = 0; a < 5; a++) {
            double e = isnan(vel[a]) ? INFINITY : fabs(vel[a]);
            if (e > v->max_velocity_deviation) v->max_velocity_deviation = e;
          }
          if (v->compared == 0 || dmax > v->max_deviation) {
            v->max_deviation = dmax;
            v->max_tick = k;
          }
          v->compared++;
          if (dmax > o.tolerance) {
            if (v->deviating == 0)
              problem(v, ml, "the state of tick %lld deviates from the re-simulation by %.3g",
                      (long long)k, dmax);
            v->deviating++;
          }
        }
      }
      free(order);
      wham_sim_destroy(sim);
      if (k >= last_tick && ok) {
        v->outcome = v->deviating ? WHAM_REPLAY_VERIFY_DEVIATES : WHAM_REPLAY_VERIFY_MATCH;
      } else if (v->deviating) {
        v->outcome = WHAM_REPLAY_VERIFY_DEVIATES;
      }
    }
  }
  if (v->compared == 0) v->max_tick = -1;
  v->log_ok = log_ok;
  return WHAM_OK;
}

/* replay_draw.c: the draw structs (draw.h) of a collected run. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "replay.h"
#include "replay_internal.h"

static wham_draw_contact contact_of(const wham_contact_t *c) {
  wham_draw_contact d;
  d.point = (wham_vec2){c->point[0], c->point[1]};
  d.normal = (wham_vec2){c->normal[0], c->normal[1]};
  d.body = c->body == WHAM_CONTACT_T_BODY_LEFT    ? WHAM_BODY_LEFT
           : c->body == WHAM_CONTACT_T_BODY_RIGHT ? WHAM_BODY_RIGHT
                                                  : WHAM_BODY_PALM;
  return d;
}

static int finger_of(int v) { return v == 0 ? WHAM_LEFT : v == 1 ? WHAM_RIGHT : -1; }

static wham_config config_of(const wham_config_t *c) {
  wham_config q;
  q.x = c->x;
  q.y = c->y;
  q.phi = c->phi;
  q.theta[0] = c->theta[0];
  q.theta[1] = c->theta[1];
  return q;
}

/* A range [lo, hi] as draw.h wants it: NaN at both ends when empty. */
static void range_of(double lo, double hi, double out[2]) {
  if (isnan(lo) || isnan(hi) || lo > hi) {
    out[0] = out[1] = NAN;
  } else {
    out[0] = lo;
    out[1] = hi;
  }
}

wham_status wham_replay_draw_run(const wham_replay *r, wham_draw_run *run,
                                 wham_replay_draw_store *store) {
  if (!r || !run || !store) return WHAM_ERR_INVALID_ARG;
  memset(store, 0, sizeof *store);
  *run = wham_draw_run_empty();
  run->scene = wham_replay_scene(r, NULL);

  if (r->has_plan && r->plan.num_subgoals > 0) {
    const wham_plan_t *p = &r->plan;
    store->subgoals = calloc((size_t)p->num_subgoals, sizeof *store->subgoals);
    if (!store->subgoals) return WHAM_ERR_NO_MEMORY;
    for (int i = 0; i < p->num_subgoals; i++) {
      const wham_subgoal_t *m = &p->subgoals[i];
      wham_draw_subgoal *g = &store->subgoals[i];
      g->id = m->id;
      g->parent = m->parent;
      g->kind = m->kind == WHAM_SUBGOAL_T_KIND_Y ? 'Y' : 'X';
      g->edge = m->edge_kind == WHAM_SUBGOAL_T_EDGE_CAGING ? WHAM_DRAW_EDGE_CAGING
                                                           : WHAM_DRAW_EDGE_QUASI_STATIC;
      g->q = config_of(&m->config);
      g->n_contacts = m->num_contacts < WHAM_DRAW_MAX_CONTACTS ? m->num_contacts
                                                               : WHAM_DRAW_MAX_CONTACTS;
      for (int c = 0; c < g->n_contacts; c++) g->contacts[c] = contact_of(&m->contacts[c]);
      g->velocity_finger = -1;
      g->direction = 0;
      for (int k = 0; k < p->path_length; k++) {
        if (p->path[k] != m->id) continue;
        g->on_path = true;
        /* the message names the finger of the edge that reaches a subgoal;
         * the picture wants the finger moved from it: the next one's */
        if (k + 1 < p->path_length)
          for (int j = 0; j < p->num_subgoals; j++)
            if (p->subgoals[j].id == p->path[k + 1]) {
              g->velocity_finger = finger_of(p->subgoals[j].vel_finger);
              g->direction = p->subgoals[j].direction > 0 ? 1 : p->subgoals[j].direction < 0 ? -1 : 0;
            }
      }
    }
    run->subgoals = store->subgoals;
    run->n_subgoals = p->num_subgoals;
  }

  if (r->has_traj && r->traj.num_samples > 0) {
    const wham_trajectory_t *tr = &r->traj;
    store->samples = calloc((size_t)tr->num_samples, sizeof *store->samples);
    if (!store->samples) {
      wham_replay_draw_release(store);
      return WHAM_ERR_NO_MEMORY;
    }
    for (int i = 0; i < tr->num_samples; i++) {
      wham_draw_sample *x = &store->samples[i];
      x->t = tr->t[i];
      x->theta_v = tr->theta_v[i];
      x->tau_t = tr->tau_t[i];
      x->mode = tr->mode[i];
      range_of(tr->range_min_lo[i], tr->range_min_hi[i], x->t_mu_min);
      range_of(tr->range_max_lo[i], tr->range_max_hi[i], x->t_mu_max);
      range_of(tr->inter_lo[i], tr->inter_hi[i], x->t_both);
    }
    run->samples = store->samples;
    run->n_samples = tr->num_samples;
  }
  if (r->has_traj) {
    run->velocity_finger = finger_of(r->traj.vel_finger);
    run->tau_limit = r->traj.tau_limit;
  } else if (r->n_commands > 0) {
    run->velocity_finger = finger_of(r->commands[0].vel_finger);
  }
  /* a trajectory whose segments change the velocity-controlled finger (the
   * commands say which finger each tick moves) has no single one to name */
  for (int i = 1; i < r->n_commands; i++)
    if (r->commands[i].vel_finger != r->commands[0].vel_finger) {
      run->velocity_finger = -1;
      break;
    }

  if (r->n_states > 0) {
    store->states = calloc((size_t)r->n_states, sizeof *store->states);
    if (!store->states) {
      wham_replay_draw_release(store);
      return WHAM_ERR_NO_MEMORY;
    }
    int n = 0;
    for (int i = 0; i < r->n_states; i++) {
      const wham_replay_state *s = &r->states[i];
      /* increasing t, as draw.h wants: a repeated or late state is left out */
      if (n > 0 && !(s->t > store->states[n - 1].t)) continue;
      wham_draw_state *d = &store->states[n++];
      d->t = s->t;
      d->q = s->q;
      d->n_contacts = s->n_contacts;
      d->contacts = s->n_contacts ? &r->contacts[s->first_contact] : NULL;
    }
    run->states = store->states;
    run->n_states = n;
  }
  return WHAM_OK;
}

void wham_replay_draw_release(wham_replay_draw_store *store) {
  if (!store) return;
  free(store->subgoals);
  free(store->samples);
  free(store->states);
  memset(store, 0, sizeof *store);
}

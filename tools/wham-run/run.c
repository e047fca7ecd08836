/* run.c: the one-command run.
 *
 * Order of events: make a private URL, subscribe to every channel, start
 * wham-logger and wait for its first heartbeat (so that the log misses
 * nothing), start wham-plant, wham-trajectory and wham-planner, then watch
 * the bus and the children until wham-trajectory's end-of-run status. A
 * child that ends too early fails the run, named. At the end every child is
 * given grace_s to exit by itself, then SIGTERM, then SIGKILL; each is
 * reaped. Children also get PR_SET_PDEATHSIG, so that even a wham-run that
 * is killed outright leaves none behind. */
#define _GNU_SOURCE
#include "run.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "json.h"
#include "wham/plan.h"
#include "wham_channels.h"
#include "wham_convert.h"
#include "wham_node.h"

enum { C_LOGGER = 0, C_PLANT = 1, C_TRAJ = 2, C_PLANNER = 3, N_CHILD = 4 };
static const char *const child_name[N_CHILD] = {"wham-logger", "wham-plant", "wham-trajectory", "wham-planner"};

run_options run_options_default(void) {
  run_options o;
  memset(&o, 0, sizeof o);
  o.scene_path = "scenes/paper_hexagon.yaml";
  o.out_dir = "out";
  o.timeout_s = 120.0;
  o.grace_s = 2.0;
  o.replay = true;
  return o;
}

const char *run_outcome_name(run_outcome o) {
  static const char *const n[] = {"goal_reached", "goal_missed", "no_plan", "no_trajectory", "child_died",
                                  "timeout", "interrupted", "start_failed", "bad_input", "aborted"};
  return (unsigned)o <= RUN_ABORTED ? n[o] : "?";
}

typedef struct watch {
  run_report *rep;
  bool logger_up;
  bool end_of_run;
  bool traj_done_ok;
  bool traj_failed;
} watch;

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  watch *w = user;
  run_report *r = w->rep;
  if (!strcmp(channel, WHAM_CHANNEL_STATE)) {
    wham_state_t m;
    if (wham_msg_decode(&wham_msg_state, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
    r->states_seen++;
    if (!r->have_state || m.tick >= r->final_tick) {
      r->have_state = true;
      r->final_tick = m.tick;
      r->final_t = m.t;
      r->final = wham_convert_config_from_msg(&m.q);
      r->ignored[0] = m.ignored_wrong_tick;
      r->ignored[1] = m.ignored_stale;
      r->ignored[2] = m.ignored_undecodable;
    }
    wham_msg_release(&wham_msg_state, &m);
  } else if (!strcmp(channel, WHAM_CHANNEL_STATUS)) {
    wham_status_t m;
    if (wham_msg_decode(&wham_msg_status, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
    if (!strcmp(m.process, "wham-logger")) w->logger_up = true;
    if (!strcmp(m.process, "wham-trajectory") && m.end_of_run) {
      w->end_of_run = true;
      w->traj_done_ok = m.state == WHAM_STATUS_T_STATE_DONE;
      w->traj_failed = m.state == WHAM_STATUS_T_STATE_FAILED;
      snprintf(r->trajectory_verdict, sizeof r->trajectory_verdict, "%s", m.message);
    }
    wham_msg_release(&wham_msg_status, &m);
  } else if (!strcmp(channel, WHAM_CHANNEL_PLAN) && !r->have_plan) {
    wham_plan_t m;
    if (wham_msg_decode(&wham_msg_plan, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
    r->have_plan = true;
    r->plan_found = m.found;
    r->plan_iterations = m.iterations;
    r->plan_subgoals = m.num_subgoals;
    r->plan_path_length = m.path_length;
    r->planning_ms = m.planning_time_ms;
    wham_msg_release(&wham_msg_plan, &m);
  } else if (!strcmp(channel, WHAM_CHANNEL_TRAJECTORY) && !r->have_trajectory) {
    wham_trajectory_t m;
    if (wham_msg_decode(&wham_msg_trajectory, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
    r->have_trajectory = true;
    r->traj_samples = m.num_samples;
    r->traj_duration = m.num_samples > 0 ? m.t[m.num_samples - 1] + m.dt : 0.0;
    r->n_intervals = 0;
    for (int i = 0; i < m.num_samples; i++) {
      run_interval *last = r->n_intervals > 0 ? &r->intervals[r->n_intervals - 1] : NULL;
      if (last && last->mode == m.mode[i]) {
        last->t1 = m.t[i] + m.dt;
      } else if (r->n_intervals < RUN_MAX_INTERVALS) {
        run_interval *v = &r->intervals[r->n_intervals++];
        v->mode = m.mode[i];
        v->t0 = m.t[i];
        v->t1 = m.t[i] + m.dt;
      }
    }
    wham_msg_release(&wham_msg_trajectory, &m);
  }
}

static void say(FILE *progress, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void say(FILE *progress, const char *fmt, ...) {
  if (!progress) return;
  va_list ap;
  va_start(ap, fmt);
  fprintf(progress, "wham-run: ");
  vfprintf(progress, fmt, ap);
  fputc('\n', progress);
  fflush(progress);
  va_end(ap);
}

/* fork + exec bin_dir/name argv; the child's stdout goes to stderr. */
static pid_t spawn(const char *bin_dir, const char *name, char *const argv[]) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", bin_dir, name);
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid != 0) return pid;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(127);
  /* the parent's handlers do not survive exec, but its mask and ignored signals would */
  signal(SIGPIPE, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, NULL);
  dup2(2, 1);
  execv(path, argv);
  fprintf(stderr, "wham-run: cannot execute %s: %s\n", path, strerror(errno));
  _exit(127);
}

/* Reap any child that ended; true when child i has. */
static void reap(run_report *r, bool exited[N_CHILD]) {
  for (int i = 0; i < N_CHILD; i++) {
    if (r->pids[i] <= 0 || exited[i]) continue;
    int st = 0;
    pid_t p = waitpid(r->pids[i], &st, WNOHANG);
    if (p == r->pids[i] || (p < 0 && errno == ECHILD)) {
      exited[i] = true;
      r->exit_status[i] = p == r->pids[i] ? st : -1;
    }
  }
}

static void describe_exit(char *buf, size_t n, const char *name, int st) {
  if (st >= 0 && WIFSIGNALED(st))
    snprintf(buf, n, "%s was killed by signal %d (%s)", name, WTERMSIG(st), strsignal(WTERMSIG(st)));
  else if (st >= 0 && WIFEXITED(st))
    snprintf(buf, n, "%s exited with status %d", name, WEXITSTATUS(st));
  else
    snprintf(buf, n, "%s ended", name);
}

static bool all_exited(const run_report *r, const bool exited[N_CHILD]) {
  for (int i = 0; i < N_CHILD; i++)
    if (r->pids[i] > 0 && !exited[i]) return false;
  return true;
}

/* Wait up to grace_s for every child, then SIGTERM, then SIGKILL; reap all. */
static void stop_all(lcm_t *lcm, const run_options *o, run_report *r, bool exited[N_CHILD], double grace_s) {
  for (int phase = 0; phase < 3; phase++) {
    if (phase > 0)
      for (int i = 0; i < N_CHILD; i++)
        if (r->pids[i] > 0 && !exited[i]) kill(r->pids[i], phase == 1 ? SIGTERM : SIGKILL);
    /* first wait: as long as the caller says; after SIGTERM: o->grace_s for a clean exit */
    double until = wham_node_monotonic_s() + (phase == 0 ? grace_s : (phase == 1 ? o->grace_s : 10.0));
    for (;;) {
      reap(r, exited);
      if (all_exited(r, exited)) return;
      if (wham_node_monotonic_s() >= until) break;
      if (lcm)
        wham_node_drain(lcm);
      usleep(5000);
    }
  }
  /* SIGKILL cannot be refused: wait for what is left */
  for (int i = 0; i < N_CHILD; i++)
    if (r->pids[i] > 0 && !exited[i]) {
      int st = 0;
      if (waitpid(r->pids[i], &st, 0) == r->pids[i]) r->exit_status[i] = st;
      exited[i] = true;
    }
}

static int code_of(run_outcome o) {
  if (o == RUN_GOAL_REACHED) return 0;
  if (o == RUN_BAD_INPUT) return 2;
  return 1;
}

static bool make_dir(const char *d) {
  char buf[600];
  snprintf(buf, sizeof buf, "%s", d);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      mkdir(buf, 0777);
      *p = '/';
    }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST) return false;
  struct stat sb;
  return stat(buf, &sb) == 0 && S_ISDIR(sb.st_mode);
}

static void write_pids(const run_options *o, const run_report *r) {
  char path[700];
  snprintf(path, sizeof path, "%s/pids", o->out_dir);
  FILE *f = fopen(path, "w");
  if (!f) return;
  fprintf(f, "wham-run %d\n", (int)getpid());
  for (int i = 0; i < N_CHILD; i++)
    if (r->pids[i] > 0) fprintf(f, "%s %d\n", child_name[i], r->pids[i]);
  fclose(f);
}

int run_execute(const run_options *o, const wham_scene *s, run_report *r, FILE *progress) {
  memset(r, 0, sizeof *r);
  r->replay_status = -1;
  for (int i = 0; i < N_CHILD; i++) r->exit_status[i] = -1;
  double t_start = wham_node_monotonic_s();
  bool exited[N_CHILD] = {false, false, false, false};
  if (!o->bin_dir || !o->out_dir || !o->scene_path || !s) {
    r->outcome = RUN_BAD_INPUT;
    snprintf(r->message, sizeof r->message, "missing option");
    return 2;
  }
  if (!make_dir(o->out_dir)) {
    r->outcome = RUN_BAD_INPUT;
    snprintf(r->message, sizeof r->message, "%s: cannot create the output directory: %s", o->out_dir,
             strerror(errno));
    return 2;
  }
  snprintf(r->log_path, sizeof r->log_path, "%s/run.lcmlog", o->out_dir);
  if (o->url) {
    snprintf(r->url, sizeof r->url, "%s", o->url);
  } else if (wham_node_private_url(r->url, sizeof r->url, NULL) != WHAM_OK) {
    r->outcome = RUN_START_FAILED;
    snprintf(r->message, sizeof r->message, "cannot pick a private LCM URL (no free UDP port)");
    return 1;
  }
  if (wham_node_signals_install() != WHAM_OK) {
    r->outcome = RUN_START_FAILED;
    snprintf(r->message, sizeof r->message, "cannot install signal handlers");
    return 1;
  }
  char err[256];
  lcm_t *lcm = wham_node_lcm_create(r->url, err, sizeof err);
  if (!lcm) {
    r->outcome = RUN_START_FAILED;
    snprintf(r->message, sizeof r->message, "%s", err);
    return 1;
  }
  watch w = {r, false, false, false, false};
  lcm_subscription_t *sub = lcm_subscribe(lcm, WHAM_CHANNELS_ALL, on_message, &w);
  if (sub) lcm_subscription_set_queue_capacity(sub, 10000);
  say(progress, "private LCM URL %s", r->url);

  char seed_s[32];
  snprintf(seed_s, sizeof seed_s, "%llu", (unsigned long long)o->seed);
  char *url = r->url;
  char *scene = (char *)o->scene_path;
  char *argv_logger[] = {"wham-logger", "--lcm-url", url, "--out", r->log_path, "--timeout", "600", NULL};
  char idle_s[32];
  snprintf(idle_s, sizeof idle_s, "%.17g", o->timeout_s);
  char *argv_plant[10 + RUN_MAX_EXTRA_ARGS + 1];
  int k = 0;
  argv_plant[k++] = "wham-plant";
  argv_plant[k++] = scene;
  argv_plant[k++] = "--lcm-url";
  argv_plant[k++] = url;
  argv_plant[k++] = "--idle-timeout"; /* the plant waits no longer than the run may last */
  argv_plant[k++] = idle_s;
  if (o->mu) {
    argv_plant[k++] = "--mu";
    argv_plant[k++] = (char *)o->mu;
  }
  if (o->have_seed) {
    argv_plant[k++] = "--seed";
    argv_plant[k++] = seed_s;
  }
  for (int i = 0; i < o->n_plant_args && i < RUN_MAX_EXTRA_ARGS; i++) argv_plant[k++] = (char *)o->plant_args[i];
  argv_plant[k] = NULL;
  char *argv_traj[] = {"wham-trajectory", scene, "--lcm-url", url, o->have_seed ? "--seed" : NULL, seed_s, NULL};
  /* --once: the planner's job in a run ends when wham-trajectory has the plan */
  char *argv_planner[] = {"wham-planner", scene, "--lcm-url", url, "--once", o->have_seed ? "--seed" : NULL, seed_s, NULL};

  run_outcome outcome = RUN_GOAL_MISSED;
  r->pids[C_LOGGER] = spawn(o->bin_dir, "wham-logger", argv_logger);
  if (r->pids[C_LOGGER] < 0) {
    outcome = RUN_START_FAILED;
    snprintf(r->message, sizeof r->message, "cannot fork: %s", strerror(errno));
    r->pids[C_LOGGER] = 0;
    goto stop;
  }
  /* the logger first, so that the log holds the run from its first message */
  double until = wham_node_monotonic_s() + 10.0;
  while (!w.logger_up) {
    reap(r, exited);
    if (exited[C_LOGGER]) {
      outcome = RUN_START_FAILED;
      describe_exit(r->message, sizeof r->message, "wham-logger", r->exit_status[C_LOGGER]);
      goto stop;
    }
    if (wham_node_monotonic_s() > until) {
      outcome = RUN_START_FAILED;
      snprintf(r->message, sizeof r->message, "wham-logger sent no heartbeat within 10 s");
      goto stop;
    }
    if (wham_node_handle(lcm, 20) == WHAM_NODE_STOP) {
      outcome = RUN_INTERRUPTED;
      snprintf(r->message, sizeof r->message, "interrupted by signal %d", wham_node_stop_signal());
      goto stop;
    }
  }
  char *const *argvs[N_CHILD] = {argv_logger, argv_plant, argv_traj, argv_planner};
  for (int i = C_PLANT; i < N_CHILD; i++) {
    r->pids[i] = spawn(o->bin_dir, child_name[i], argvs[i]);
    if (r->pids[i] < 0) {
      r->pids[i] = 0;
      outcome = RUN_START_FAILED;
      snprintf(r->message, sizeof r->message, "cannot fork %s: %s", child_name[i], strerror(errno));
      goto stop;
    }
  }
  write_pids(o, r);
  say(progress, "started wham-logger %d, wham-plant %d, wham-trajectory %d, wham-planner %d", r->pids[0], r->pids[1], r->pids[2], r->pids[3]);

  for (;;) {
    if (w.end_of_run) break;
    if (wham_node_monotonic_s() - t_start > o->timeout_s) {
      outcome = RUN_TIMEOUT;
      snprintf(r->message, sizeof r->message, "the run did not end within %.0f s", o->timeout_s);
      goto stop;
    }
    wham_node_event ev = wham_node_handle(lcm, 20);
    if (ev == WHAM_NODE_STOP) {
      outcome = RUN_INTERRUPTED;
      snprintf(r->message, sizeof r->message, "interrupted by signal %d", wham_node_stop_signal());
      goto stop;
    }
    reap(r, exited);
    for (int i = 0; i < N_CHILD; i++) {
      if (!exited[i]) continue;
      int st = r->exit_status[i];
      bool clean = st >= 0 && WIFEXITED(st) && WEXITSTATUS(st) == 0;
      if (i == C_PLANNER && clean) continue; /* its job is done once the plan is acknowledged */
      /* a child that ended may have said why on the bus just before: LCM's receive thread may not
       * have queued it yet, so listen a little before judging */
      double listen_until = wham_node_monotonic_s() + 0.5;
      while (!w.end_of_run && wham_node_monotonic_s() < listen_until)
        if (wham_node_handle(lcm, 10) == WHAM_NODE_STOP) break;
      if (w.end_of_run) break;
      if (i == C_PLANNER && st >= 0 && WIFEXITED(st) && WEXITSTATUS(st) == 1) {
        outcome = r->have_plan && !r->plan_found ? RUN_NO_PLAN : RUN_CHILD_DIED;
        if (outcome == RUN_NO_PLAN)
          snprintf(r->message, sizeof r->message, "no plan: wham-planner found no path to the goal");
        else
          describe_exit(r->message, sizeof r->message, "wham-planner", st);
      } else if (st >= 0 && WIFEXITED(st) && WEXITSTATUS(st) == 2) {
        outcome = RUN_BAD_INPUT;
        char d[200];
        describe_exit(d, sizeof d, child_name[i], st);
        snprintf(r->message, sizeof r->message, "%s (bad input)", d);
      } else {
        outcome = RUN_CHILD_DIED;
        char d[200];
        describe_exit(d, sizeof d, child_name[i], st);
        snprintf(r->message, sizeof r->message, "%s before the run ended (last state tick %lld)", d,
                 (long long)(r->have_state ? r->final_tick : -1));
      }
      goto stop;
    }
  }
  /* the end of the run: the verdict of wham-trajectory, checked against the last state */
  wham_node_drain(lcm);
  if (w.traj_failed && !strncmp(r->trajectory_verdict, "run aborted: ", 13)) {
    outcome = RUN_ABORTED;
    snprintf(r->message, sizeof r->message, "wham-trajectory: %s", r->trajectory_verdict);
  } else if (w.traj_failed && !r->have_trajectory) {
    outcome = r->have_plan && !r->plan_found ? RUN_NO_PLAN : RUN_NO_TRAJECTORY;
    snprintf(r->message, sizeof r->message, "%s: %s", outcome == RUN_NO_PLAN ? "no plan" : "no trajectory",
             r->trajectory_verdict);
  } else if (r->have_state) {
    r->goal_error[0] = fabs(r->final.x - s->goal.pose.x);
    r->goal_error[1] = fabs(r->final.y - s->goal.pose.y);
    r->goal_error[2] = fabs(wham_wrap_angle(r->final.phi - s->goal.pose.phi));
    r->reached = wham_plan_at_goal(s, &r->final);
    if (r->reached != w.traj_done_ok) {
      outcome = RUN_GOAL_MISSED;
      snprintf(r->message, sizeof r->message,
               "wham-trajectory says the goal was %s but the last state seen (tick %lld) is %s it",
               w.traj_done_ok ? "reached" : "missed", (long long)r->final_tick, r->reached ? "within" : "outside");
      r->reached = false;
    } else {
      outcome = r->reached ? RUN_GOAL_REACHED : RUN_GOAL_MISSED;
      if (!r->reached) snprintf(r->message, sizeof r->message, "%s", r->trajectory_verdict[0] ? r->trajectory_verdict : "goal missed");
    }
  } else {
    outcome = RUN_GOAL_MISSED;
    snprintf(r->message, sizeof r->message, "the run ended without a state from the plant: %s",
             r->trajectory_verdict);
  }
stop:
  /* after the end of the run the children stop by themselves; otherwise they would wait for nothing */
  stop_all(lcm, o, r, exited,
           (outcome == RUN_GOAL_REACHED || outcome == RUN_GOAL_MISSED || outcome == RUN_NO_PLAN ||
            outcome == RUN_NO_TRAJECTORY || outcome == RUN_ABORTED) ? o->grace_s : 0.0);
  wham_node_drain(lcm);
  /* a child that had to be killed after the end is a failure too, not silence */
  if (outcome == RUN_GOAL_REACHED || outcome == RUN_GOAL_MISSED) {
    for (int i = 0; i < N_CHILD; i++) {
      int st = r->exit_status[i];
      if (r->pids[i] > 0 && st >= 0 && WIFSIGNALED(st)) {
        char d[200];
        describe_exit(d, sizeof d, child_name[i], st);
        snprintf(r->message, sizeof r->message, "%s after the end of the run", d);
        outcome = RUN_CHILD_DIED;
        break;
      }
    }
  }
  if (sub) lcm_unsubscribe(lcm, sub);
  lcm_destroy(lcm);
  r->outcome = outcome;
  r->wall_s = wham_node_monotonic_s() - t_start;
  if (o->replay && r->pids[C_LOGGER] > 0 && outcome != RUN_INTERRUPTED) {
    char path[1024];
    snprintf(path, sizeof path, "%s/wham-replay", o->bin_dir);
    if (access(path, X_OK) == 0) {
      char *argv_replay[] = {"wham-replay", r->log_path, "--out", (char *)o->out_dir, NULL};
      pid_t p = spawn(o->bin_dir, "wham-replay", argv_replay);
      if (p > 0) {
        int st = 0;
        pid_t got;
        while ((got = waitpid(p, &st, 0)) < 0 && errno == EINTR) {
        }
        r->replay_ran = true;
        r->replay_status = got == p && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      }
    }
  }
  return code_of(outcome);
}

static const char *mode_name(int m) {
  switch (m) {
  case WHAM_TRAJECTORY_T_MODE_QUASI_STATIC: return "quasi-static";
  case WHAM_TRAJECTORY_T_MODE_DYNAMIC: return "dynamic";
  case WHAM_TRAJECTORY_T_MODE_CAGING: return "caging";
  default: return "?";
  }
}

static void print_json(const run_options *o, const run_report *r, const wham_scene *s, FILE *out) {
  wham_json j;
  wham_json_init(&j, out);
  wham_json_begin_object(&j);
  wham_json_key(&j, "scene");
  wham_json_string(&j, s->name);
  wham_json_key(&j, "outcome");
  wham_json_string(&j, run_outcome_name(r->outcome));
  wham_json_key(&j, "goal_reached");
  wham_json_bool(&j, r->outcome == RUN_GOAL_REACHED);
  wham_json_key(&j, "message");
  wham_json_string(&j, r->message);
  wham_json_key(&j, "url");
  wham_json_string(&j, r->url);
  wham_json_key(&j, "log");
  wham_json_string(&j, r->log_path);
  wham_json_key(&j, "plan");
  if (r->have_plan) {
    wham_json_begin_object(&j);
    wham_json_key(&j, "found");
    wham_json_bool(&j, r->plan_found);
    wham_json_key(&j, "iterations");
    wham_json_int(&j, r->plan_iterations);
    wham_json_key(&j, "subgoals");
    wham_json_int(&j, r->plan_subgoals);
    wham_json_key(&j, "path_length");
    wham_json_int(&j, r->plan_path_length);
    wham_json_key(&j, "ms");
    wham_json_number(&j, r->planning_ms);
    wham_json_end_object(&j);
  } else {
    wham_json_null(&j);
  }
  wham_json_key(&j, "trajectory");
  if (r->have_trajectory) {
    wham_json_begin_object(&j);
    wham_json_key(&j, "samples");
    wham_json_int(&j, r->traj_samples);
    wham_json_key(&j, "duration");
    wham_json_number(&j, r->traj_duration);
    wham_json_key(&j, "modes");
    wham_json_begin_array(&j);
    for (int i = 0; i < r->n_intervals; i++) {
      wham_json_begin_object(&j);
      wham_json_key(&j, "mode");
      wham_json_string(&j, mode_name(r->intervals[i].mode));
      wham_json_key(&j, "t0");
      wham_json_number(&j, r->intervals[i].t0);
      wham_json_key(&j, "t1");
      wham_json_number(&j, r->intervals[i].t1);
      wham_json_end_object(&j);
    }
    wham_json_end_array(&j);
    wham_json_end_object(&j);
  } else {
    wham_json_null(&j);
  }
  wham_json_key(&j, "final");
  if (r->have_state) {
    wham_json_begin_object(&j);
    wham_json_key(&j, "tick");
    wham_json_int(&j, r->final_tick);
    wham_json_key(&j, "t");
    wham_json_number(&j, r->final_t);
    double q[5] = {r->final.x, r->final.y, r->final.phi, r->final.theta[0], r->final.theta[1]};
    wham_json_key(&j, "q");
    wham_json_numbers(&j, q, 5);
    wham_json_key(&j, "goal_error");
    wham_json_numbers(&j, r->goal_error, 3);
    wham_json_key(&j, "ignored_wrong_tick");
    wham_json_int(&j, r->ignored[0]);
    wham_json_key(&j, "ignored_stale");
    wham_json_int(&j, r->ignored[1]);
    wham_json_key(&j, "ignored_undecodable");
    wham_json_int(&j, r->ignored[2]);
    wham_json_key(&j, "states_seen");
    wham_json_int(&j, r->states_seen);
    wham_json_end_object(&j);
  } else {
    wham_json_null(&j);
  }
  wham_json_key(&j, "pids");
  wham_json_begin_object(&j);
  for (int i = 0; i < N_CHILD; i++) {
    wham_json_key(&j, child_name[i]);
    wham_json_int(&j, r->pids[i]);
  }
  wham_json_end_object(&j);
  wham_json_key(&j, "wall_s");
  wham_json_number(&j, r->wall_s);
  wham_json_key(&j, "replay_status");
  wham_json_int(&j, r->replay_status);
  wham_json_end_object(&j);
  wham_json_finish(&j);
  (void)o;
}

void run_print_summary(const run_options *o, const run_report *r, const wham_scene *s, bool json, FILE *out) {
  if (json) {
    print_json(o, r, s, out);
    return;
  }
  fprintf(out, "wham-run: scene %s (%s), seed %llu, friction %s\n", s->name, o->scene_path,
          (unsigned long long)(o->have_seed ? o->seed : s->planner.seed), o->mu ? o->mu : "nominal");
  if (r->have_plan)
    fprintf(out, "plan: %s after %d iterations, %d subgoals, path of %d subgoals, %.1f ms\n",
            r->plan_found ? "found" : "NOT found", r->plan_iterations, r->plan_subgoals, r->plan_path_length,
            r->planning_ms);
  else
    fprintf(out, "plan: none received\n");
  if (r->have_trajectory) {
    fprintf(out, "trajectory: %d samples, %.3f s; mode timeline:\n", r->traj_samples, r->traj_duration);
    for (int i = 0; i < r->n_intervals; i++)
      fprintf(out, "  %-12s %6.3f - %6.3f s\n", mode_name(r->intervals[i].mode), r->intervals[i].t0,
              r->intervals[i].t1);
  } else {
    fprintf(out, "trajectory: none received\n");
  }
  if (r->have_state) {
    fprintf(out, "plant: %lld ticks, %.3f s simulated; commands ignored: %d wrong tick, %d stale, %d undecodable\n",
            (long long)r->final_tick, r->final_t, r->ignored[0], r->ignored[1], r->ignored[2]);
    fprintf(out, "final pose: x %.6f m, y %.6f m, phi %.6f rad; error %.4f m, %.4f m, %.4f rad "
                 "(tolerance %.4f m, %.4f m, %.4f rad)\n",
            r->final.x, r->final.y, r->final.phi, r->goal_error[0], r->goal_error[1], r->goal_error[2],
            s->goal.tolerance[0], s->goal.tolerance[1], s->goal.tolerance[2]);
  }
  fprintf(out, "goal: %s\n", r->outcome == RUN_GOAL_REACHED ? "reached" : "NOT reached");
  if (r->outcome != RUN_GOAL_REACHED) fprintf(out, "run failed (%s): %s\n", run_outcome_name(r->outcome), r->message);
  fprintf(out, "duration: %.2f s wall; log %s", r->wall_s, r->log_path);
  if (r->replay_ran) fprintf(out, "; wham-replay exit %d", r->replay_status);
  fputc('\n', out);
}

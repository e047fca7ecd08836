/* Fuzz target: wham-replay's reading of an LCM log file and everything it
 * does with the log short of drawing: the bytes become the log file (a
 * memory file, or a temporary file where there is none), and the reader,
 * the summary, the re-simulation check, the JSON and text reports and the
 * conversion to the draw structs run on it. Each must return a status and
 * never crash, leak or read out of bounds; the reports must hold together
 * (bytes read within the file, counts within what was read). */
#define _GNU_SOURCE
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "replay.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int log_fd = -1;
static char log_path[64];
static FILE *sink;

static void fuzz_log_init(void) {
#ifdef MFD_CLOEXEC
  log_fd = memfd_create("wham_fuzz_log", MFD_CLOEXEC);
  if (log_fd >= 0) snprintf(log_path, sizeof log_path, "/proc/self/fd/%d", log_fd);
#endif
  if (log_fd < 0) {
    snprintf(log_path, sizeof log_path, "/tmp/wham_fuzz_logXXXXXX");
    log_fd = mkstemp(log_path);
    if (log_fd < 0) abort();
    unlink(log_path); /* keep it open; reopen through /proc */
    snprintf(log_path, sizeof log_path, "/proc/self/fd/%d", log_fd);
  }
  sink = fopen("/dev/null", "w");
  if (!sink) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (log_fd < 0) fuzz_log_init();
  if (ftruncate(log_fd, 0) != 0) abort();
  size_t done = 0;
  while (done < size) {
    ssize_t k = pwrite(log_fd, data + done, size - done, (off_t)done);
    if (k <= 0) abort();
    done += (size_t)k;
  }

  wham_replay *r = wham_replay_create();
  if (!r) abort();
  wham_replay_read_report rd;
  char err[256];
  wham_status st = wham_replay_read_file(r, log_path, &rd, err, sizeof err);
  if (st != WHAM_OK && st != WHAM_ERR_IO && st != WHAM_ERR_NO_MEMORY) abort();
  if (st == WHAM_OK) {
    if (rd.bytes != (int64_t)size || rd.good_bytes < 0 || rd.good_bytes > rd.bytes) abort();
    if (rd.events < 0 || rd.skipped_events < 0) abort();
    if (rd.truncated != (rd.good_bytes < rd.bytes)) abort();
    if (wham_replay_wham_events(r) + wham_replay_other_events(r) != rd.events) abort();
  }

  wham_replay_summary sum;
  wham_replay_summarize(r, &sum);
  int nc = 0, ns = 0;
  wham_replay_commands(r, &nc);
  wham_replay_states(r, &ns);
  /* at most one interval per trajectory sample (or command without one) */
  if (sum.n_intervals < 0 || sum.n_intervals > (sum.has_trajectory ? sum.traj_samples : nc)) abort();
  if (sum.n_commands != nc || sum.n_states != ns) abort();
  if (memchr(sum.scene_name, '\0', sizeof sum.scene_name) == NULL ||
      memchr(sum.scene_error, '\0', sizeof sum.scene_error) == NULL ||
      memchr(sum.end_message, '\0', sizeof sum.end_message) == NULL)
    abort();

  wham_replay_verify_report v;
  wham_status vs = wham_replay_verify(r, NULL, st == WHAM_OK && rd.truncated, &v);
  if (vs != WHAM_OK && vs != WHAM_ERR_NO_MEMORY) abort();
  if (vs == WHAM_OK) {
    if (v.n_listed < 0 || v.n_listed > 8 || v.problems < v.n_listed) abort();
    if (v.steps < 0 || v.steps > (int64_t)nc + ns) abort(); /* one step per command or state */
    for (int i = 0; i < v.n_listed; i++)
      if (memchr(v.problem[i], '\0', sizeof v.problem[i]) == NULL) abort();
  }
  wham_replay_write_json(sink, &sum, vs == WHAM_OK ? &v : NULL);
  wham_replay_write_text(sink, &sum, vs == WHAM_OK ? &v : NULL);
  fflush(sink);

  wham_draw_run run;
  wham_replay_draw_store store;
  if (wham_replay_draw_run(r, &run, &store) == WHAM_OK) wham_replay_draw_release(&store);
  wham_replay_destroy(r);
  return 0;
}

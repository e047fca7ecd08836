/* Temporary directories of a test program under /tmp, removed with all they
 * hold when the process that made them exits (a Check case runs in a forked
 * child: what it makes goes at its end, what main() makes at the program's
 * end). Set WHAM_TEST_KEEP=1 to keep them for a look after a failure. */
#ifndef WHAM_TESTS_TMPDIR_H
#define WHAM_TESTS_TMPDIR_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#define TMPDIR_MAX 64

static char tmpdir_paths[TMPDIR_MAX][200];
static pid_t tmpdir_owner[TMPDIR_MAX];
static int tmpdir_count;

/* Removes path and everything below it; symbolic links are removed, not followed. */
static void tmpdir_remove_tree(const char *path) {
  struct stat st;
  if (lstat(path, &st) != 0) return;
  if (S_ISDIR(st.st_mode)) {
    DIR *d = opendir(path);
    if (d) {
      struct dirent *e;
      while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        char sub[1024];
        if (snprintf(sub, sizeof sub, "%s/%s", path, e->d_name) >= (int)sizeof sub) continue;
        tmpdir_remove_tree(sub);
      }
      closedir(d);
    }
    rmdir(path);
  } else {
    unlink(path);
  }
}

static void tmpdir_cleanup(void) {
  const char *keep = getenv("WHAM_TEST_KEEP");
  if (keep && *keep && strcmp(keep, "0") != 0) return;
  pid_t me = getpid();
  for (int i = 0; i < tmpdir_count; i++)
    if (tmpdir_owner[i] == me) tmpdir_remove_tree(tmpdir_paths[i]);
}

/* Makes /tmp/PREFIX_TAG_XXXXXX in buf (n bytes); NULL when it cannot. */
static inline char *tmpdir_make(char *buf, size_t n, const char *prefix, const char *tag) {
  static int registered;
  if (snprintf(buf, n, "/tmp/%s_%s_XXXXXX", prefix, tag) >= (int)n) return NULL;
  if (!mkdtemp(buf)) return NULL;
  if (!registered) {
    atexit(tmpdir_cleanup);
    registered = 1;
  }
  if (tmpdir_count < TMPDIR_MAX && strlen(buf) < sizeof tmpdir_paths[0]) {
    strcpy(tmpdir_paths[tmpdir_count], buf);
    tmpdir_owner[tmpdir_count] = getpid();
    tmpdir_count++;
  }
  return buf;
}

#endif

/* A user's first program against libwham: load a scene, count its contacts. */
#include <stdio.h>

#include <wham/contact.h>
#include <wham/scene.h>

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: outside SCENE\n");
    return 2;
  }
  wham_scene s;
  wham_error e;
  if (wham_scene_load(argv[1], &s, &e) != WHAM_OK) {
    fprintf(stderr, "%s:%d: %s\n", e.file, e.line, e.message);
    return 2;
  }
  wham_config q = wham_scene_initial_config(&s);
  wham_contact c[WHAM_MAX_CONTACTS];
  int n = 0;
  if (wham_contacts_find(&s, &q, NULL, c, WHAM_MAX_CONTACTS, &n) != WHAM_OK) return 1;
  printf("%s: %d contacts\n", s.name, n);
  return n == 4 ? 0 : 1;
}

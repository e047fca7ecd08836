/* A user's program against the installed message types: the plant's state
 * after a few steps, as the wham.state_t that wham-plant publishes, encoded,
 * decoded again through the validating decoder and compared; a cut copy must
 * be refused. The encoding is written to OUT for another language to read.
 *   outside-msg SCENE OUT */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <wham/lcmtypes/wham_msg.h>
#include <wham/sim.h>

int main(int argc, char **argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: outside-msg SCENE OUT\n");
    return 2;
  }
  wham_scene s;
  wham_error e;
  if (wham_scene_load(argv[1], &s, &e) != WHAM_OK) {
    fprintf(stderr, "%s:%d: %s\n", e.file, e.line, e.message);
    return 2;
  }
  wham_status st;
  wham_sim *sim = wham_sim_create(&s, NULL, &st);
  if (!sim) return 1;
  double th[2] = {s.finger[0].angle, s.finger[1].angle}, tau[2];
  wham_scene_gravity_torques(&s, th, tau);
  for (int i = 0; i < 10; i++)
    if (wham_sim_step(sim, tau) != WHAM_OK) return 1;
  wham_sim_state x = wham_sim_get_state(sim);
  const wham_sim_contact *sc = NULL;
  int n = wham_sim_contacts(sim, &sc);

  wham_contact_t c[WHAM_MAX_CONTACTS];
  memset(c, 0, sizeof c);
  for (int i = 0; i < n; i++) {
    c[i].body = (int8_t)sc[i].contact.body;
    c[i].kind = (int8_t)sc[i].contact.kind;
    c[i].object_feature = (int16_t)sc[i].contact.object_feature;
    c[i].body_feature = (int16_t)sc[i].contact.body_feature;
    c[i].point[0] = sc[i].contact.point.x;
    c[i].point[1] = sc[i].contact.point.y;
    c[i].normal[0] = sc[i].contact.normal.x;
    c[i].normal[1] = sc[i].contact.normal.y;
    c[i].gap = sc[i].contact.gap;
    c[i].p_n = sc[i].p_n;
    c[i].mode = (int8_t)sc[i].mode;
  }
  wham_state_t m;
  memset(&m, 0, sizeof m);
  m.tick = (int64_t)x.tick;
  m.t = x.t;
  m.q.x = x.q.x;
  m.q.y = x.q.y;
  m.q.phi = x.q.phi;
  m.q.theta[0] = x.q.theta[0];
  m.q.theta[1] = x.q.theta[1];
  memcpy(m.qd_object, x.x_dot, sizeof m.qd_object);
  memcpy(m.theta_dot, x.theta_dot, sizeof m.theta_dot);
  m.num_contacts = n;
  m.contacts = c;
  m.last_command_tick = -1;
  wham_sim_destroy(sim);

  void *buf = NULL;
  size_t len = 0;
  if (wham_msg_encode(&wham_msg_state, &m, &buf, &len) != WHAM_OK) return 1;
  wham_state_t d;
  if (wham_msg_decode(&wham_msg_state, buf, len, &d) != WHAM_OK) return 1;
  int same = d.tick == m.tick && d.t == m.t && d.q.x == m.q.x && d.q.phi == m.q.phi && d.num_contacts == n;
  for (int i = 0; same && i < n; i++)
    same = d.contacts[i].p_n == c[i].p_n && d.contacts[i].point[0] == c[i].point[0] && d.contacts[i].body == c[i].body;
  wham_msg_release(&wham_msg_state, &d);
  wham_state_t cut;
  int refused = wham_msg_decode(&wham_msg_state, buf, len - 1, &cut) == WHAM_ERR_PARSE;
  FILE *f = fopen(argv[2], "wb");
  int written = f && fwrite(buf, 1, len, f) == len;
  if (f && fclose(f) != 0) written = 0;
  free(buf);
  printf("%s %zu bytes, tick %lld, %d contacts, x %.17g, round trip %s, cut copy %s\n",
         wham_msg_type_name(&wham_msg_state), len, (long long)m.tick, n, m.q.x, same ? "ok" : "DIFFERS",
         refused ? "refused" : "ACCEPTED");
  return same && refused && written && n > 0 ? 0 : 1;
}

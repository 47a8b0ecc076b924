#include "lcm.h"

#include <setjmp.h>
#include <signal.h>
#include <string.h>
#include <stdarg.h>
#include <cmocka.h>

/* What the node published: its actions and statuses, parsed. */
static void on_message(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  tlcm_node *n = user;
  int action = !strcmp(ch, MLCM_CH_ACTION);
  int r = action ? mlcm_action_parse(rb->data, (int)rb->data_size, &n->action)
                 : mlcm_status_parse(rb->data, (int)rb->data_size, &n->status);
  int *count = r != MLCM_ACCEPT ? &n->bad : action ? &n->actions
                                                   : &n->statuses;
  (*count)++;
}

mlcm_pnode_cfg tlcm_pnode_cfg(const char *domain, const char *terrain, mcp_planner_kind kind,
                              double budget) {
  mlcm_pnode_cfg cfg;
  mlcm_pnode_cfg_default(&cfg);
  if (domain) cfg.opts.world.domain = domain;
  if (terrain) cfg.opts.world.terrain = terrain;
  cfg.opts.planner.kind = kind;
  cfg.opts.planner.budget = budget;
  cfg.no_deadline = 1;
  return cfg;
}

mlcm_snode_cfg tlcm_snode_cfg(const char *terrain, double duration) {
  mlcm_snode_cfg cfg;
  mlcm_snode_cfg_default(&cfg);
  cfg.lockstep = 1;
  cfg.lockstep_timeout = 0.05;
  cfg.status_wait = 0.05;
  cfg.opts.world.terrain = terrain;
  cfg.opts.episode.duration = duration;
  return cfg;
}

void tlcm_node_open(tlcm_node *n, const mlcm_pnode_cfg *cfg) {
  n->lcm = lcm_create("memq://");
  if (!n->lcm) fail_msg("lcm_create(memq://) failed");
  char why[256] = "";
  n->node = mlcm_pnode_create(cfg, n->lcm, why, sizeof why);
  if (!n->node) fail_msg("planner node: %s", why);
  lcm_subscribe(n->lcm, MLCM_CH_ACTION, on_message, n);
  lcm_subscribe(n->lcm, MLCM_CH_STATUS, on_message, n);
}

void tlcm_node_close(tlcm_node *n) {
  mlcm_pnode_free(n->node);
  lcm_destroy(n->lcm);
  n->node = NULL;
  n->lcm = NULL;
}

int tlcm_node_step(tlcm_node *n) {
  int planned = mlcm_pnode_step(n->node, 0.05);
  while (lcm_handle_timeout(n->lcm, 0) > 0) {
  }
  return planned;
}

void tlcm_publish_state(tlcm_node *n, const mcplan_robot_state_t *msg, uint8_t *buf,
                        int cap) {
  int len = mcplan_robot_state_t_encode(buf, 0, cap, msg);
  assert_true(len > 0);
  lcm_publish(n->lcm, MLCM_CH_STATE, buf, len);
}

void tlcm_publish_state_v2(tlcm_node *n, const mcplan_robot_state_t *msg, uint8_t *buf,
                           int cap) {
  static mcplan_robot_state_v2_t old;
  mlcm_state_to_v2(&old, msg);
  int len = mcplan_robot_state_v2_t_encode(buf, 0, cap, &old);
  assert_true(len > 0);
  lcm_publish(n->lcm, MLCM_CH_STATE, buf, len);
}

void tlcm_publish_terrain(tlcm_node *n, const mcplan_terrain_t *msg, uint8_t *buf,
                          int cap) {
  int len = mcplan_terrain_t_encode(buf, 0, cap, msg);
  assert_true(len > 0);
  lcm_publish(n->lcm, MLCM_CH_TERRAIN, buf, len);
}

mcp_features tlcm_cycle(mcp_world *w, void *state, int action) {
  mcp_features acc = {0};
  assert_int_equal(mcp_world_cycle(w, state, action, 0, NULL, &acc, 0, NULL, NULL), MCP_OK);
  return acc;
}

int tlcm_fake_state(tlcm_fake *f, const lcm_recv_buf_t *rb) {
  assert_int_equal(mlcm_state_parse(rb->data, (int)rb->data_size, &f->st), MLCM_ACCEPT);
  int c = f->st.cycle;
  assert_true(c >= 0 && c < 64);
  f->exec[c] = f->st.executing;
  f->states++;
  return c;
}

void tlcm_fake_send_action(tlcm_fake *f) {
  int n = mcplan_action_cmd_t_encode(f->buf, 0, sizeof f->buf, &f->a);
  assert_true(n > 0);
  lcm_publish(f->lcm, MLCM_CH_ACTION, f->buf, n);
}

void tlcm_fake_send_status(tlcm_fake *f, int64_t run, int64_t id, int cycle, int action,
                           const mcp_cycle_stats *st) {
  mcp_planner_cfg pc;
  mcp_planner_cfg_default(&pc, MCP_PLANNER_UCT);
  mlcm_pcounts cnt;
  memset(&cnt, 0, sizeof cnt);
  mlcm_status_fill(&f->s, f->dom, &pc, 1, run, id, cycle, action, st, 0.002, 1, &cnt);
  int n = mcplan_planner_status_t_encode(f->buf, 0, sizeof f->buf, &f->s);
  lcm_publish(f->lcm, MLCM_CH_STATUS, f->buf, n);
}

mlcm_sresult tlcm_world_run(mlcm_snode *node, int stop) {
  volatile sig_atomic_t flag = stop;
  mlcm_sresult res;
  assert_int_equal(mlcm_snode_run(node, &flag, &res), MCP_OK);
  return res;
}

#include "lcm.h"

#include <setjmp.h>
#include <stdarg.h>
#include <cmocka.h>

static void on_action(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  tlcm_node *n = user;
  if (mlcm_action_parse(rb->data, (int)rb->data_size, &n->action) == MLCM_ACCEPT)
    n->actions++;
  else
    n->bad++;
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  tlcm_node *n = user;
  if (mlcm_status_parse(rb->data, (int)rb->data_size, &n->status) == MLCM_ACCEPT)
    n->statuses++;
  else
    n->bad++;
}

void tlcm_node_open(tlcm_node *n, const mlcm_pnode_cfg *cfg) {
  n->lcm = lcm_create("memq://");
  if (!n->lcm) fail_msg("lcm_create(memq://) failed");
  char why[256] = "";
  n->node = mlcm_pnode_create(cfg, n->lcm, why, sizeof why);
  if (!n->node) fail_msg("planner node: %s", why);
  lcm_subscribe(n->lcm, MLCM_CH_ACTION, on_action, n);
  lcm_subscribe(n->lcm, MLCM_CH_STATUS, on_status, n);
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

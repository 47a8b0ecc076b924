/* The planner node over memq:// (LCM's in-process transport) for tests:
 * the transport, the node, and what it publishes parsed as it arrives;
 * publishing a state message and pumping node and transport. Shared by
 * the node tests and the allocation test (linked into the LCM tests only:
 * it needs libmcplan-lcm). */
#ifndef MCPLAN_TEST_LCM_H
#define MCPLAN_TEST_LCM_H

#include <stddef.h>
#include <stdint.h>

#include <lcm/lcm.h>

#include "lcm/msg.h"
#include "lcm/pnode.h"
#include "lcm/snode.h"
#include "mcplan/runtime.h"

typedef struct tlcm_node {
  lcm_t *lcm;
  mlcm_pnode *node;
  /* Its actions and statuses that parsed (the last of each), and the
   * messages on those channels that did not. */
  int actions, statuses, bad;
  mcplan_action_cmd_t action;
  mcplan_planner_status_t status;
} tlcm_node;

/* The planner node's default config planning with `kind` at `budget`
 * simulated seconds a cycle, on `domain`'s `terrain` (NULL: the default
 * for either), with no wall-clock deadline (a test's timing is not the
 * robot's). */
mlcm_pnode_cfg tlcm_pnode_cfg(const char *domain, const char *terrain, mcp_planner_kind kind,
                              double budget);

/* The world node's default config stepping in lockstep with a planner
 * in the same process (the lockstep timeout and the status wait 0.05 s:
 * a scripted planner answers at once) on `terrain` for `duration`
 * simulated seconds. */
mlcm_snode_cfg tlcm_snode_cfg(const char *terrain, double duration);

/* A memq:// transport and a node with `cfg` on it, listened to. Fails the
 * test with the reason when either cannot be made. */
void tlcm_node_open(tlcm_node *n, const mlcm_pnode_cfg *cfg);
void tlcm_node_close(tlcm_node *n);

/* One step of the node (it handles what came and plans), then everything
 * it published delivered to us. Returns whether it planned. */
int tlcm_node_step(tlcm_node *n);

/* Encodes `msg` into buf (`cap` bytes) and publishes it on the state
 * channel, or the terrain on the terrain channel. */
void tlcm_publish_state(tlcm_node *n, const mcplan_robot_state_t *msg, uint8_t *buf,
                        int cap);
void tlcm_publish_terrain(tlcm_node *n, const mcplan_terrain_t *msg, uint8_t *buf,
                          int cap);
/* `msg` as an older sender (message version 2, no contact flags) sends
 * it (mlcm_state_to_v2), published on the state channel. */
void tlcm_publish_state_v2(tlcm_node *n, const mcplan_robot_state_t *msg, uint8_t *buf,
                           int cap);

/* The world side: one cycle of `w` from `state` with `action` (it must
 * succeed); what it accumulated. */
mcp_features tlcm_cycle(mcp_world *w, void *state, int action);

/* The world node's whole run (it must return MCP_OK), with the stop flag
 * at `stop` throughout. */
mlcm_sresult tlcm_world_run(mlcm_snode *node, int stop);

/* A scripted planner answering the world node from its state handler
 * (the tests embed it and add their script): the states it saw and the
 * action each reported executing, and its message buffers. */
typedef struct tlcm_fake {
  lcm_t *lcm;
  const mcp_domain *dom;
  int states;
  int exec[64]; /* the executing action each state reported, by cycle */
  uint8_t buf[32768];
  mcplan_robot_state_t st;
  mcplan_action_cmd_t a;
  mcplan_planner_status_t s;
} tlcm_fake;

/* A state message (it must parse, for cycle 0..63) into f->st, counted
 * and its executing action noted: its cycle. */
int tlcm_fake_state(tlcm_fake *f, const lcm_recv_buf_t *rb);
/* Publish f->a on the action channel. */
void tlcm_fake_send_action(tlcm_fake *f);
/* Publish the status of UCT planner `id` for `cycle` with these stats. */
void tlcm_fake_send_status(tlcm_fake *f, int64_t run, int64_t id, int cycle, int action,
                           const mcp_cycle_stats *st);

#endif

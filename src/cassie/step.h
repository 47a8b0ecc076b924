/* Cassie's physics step: MuJoCo's mj_step1 stage by stage, with the
 * collision pairs from a cheap near-box search of our own (MuJoCo 2.2
 * tests every robot geom against every world geom) and the static boxes
 * posed once rather than every step.
 * Private to src/cassie/. */
#ifndef CASSIE_STEP_H
#define CASSIE_STEP_H

#include <mujoco/mujoco.h>

#include "mcplan/cassie.h"

/* Find the floor pairs, the robot geoms that can touch a box and the
 * bound on their reach from the pelvis. MCP_OK or MCP_ERR_CONFIG. */
int cas_step_init(cas_world *w, char *why, size_t n);
/* World poses of the box geoms (static: once per restore suffices). */
void cas_pose_boxes(const cas_ctx *c);
/* Positions, inertia, contacts, constraints (mj_fwdPosition's work). */
void cas_fwd_position(cas_ctx *c);
/* mj_step1 with cas_fwd_position. */
void cas_step1(cas_ctx *c);

#endif

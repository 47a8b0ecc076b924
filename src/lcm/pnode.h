/* The planner as an LCM node (mcplan-planner's body). Its interface is
 * public: mcplan/lcm.h (mlcm_pnode_cfg, mlcm_pcounts, mlcm_pnode_*).
 *
 * It keeps its own model of the world, built with mcp_world_create from the
 * same flags as the world's, and checks every state against it through the
 * terrain fingerprint the state carries. When the world announces another
 * terrain (the terrain message: domain, generator, seed, platforms), the
 * node rebuilds its model from that description and plans again once the
 * rebuilt platforms match the announced ones.
 *
 * The protocol, per cycle c of a run (run ids are drawn by the world):
 * state(c) in (the state at the start of c and the action executing during
 * c); action(c + 1) out, before the next boundary minus a margin; then
 * status(c). A repeated state(c) is answered again from the cache (no
 * second search, so lockstep runs stay deterministic); a state from another
 * run resets the planner (the world restarted); states from the past are
 * rejected, unless three of consecutive cycles come in a row (then the
 * world is followed).
 *
 * All memory is allocated at create (and again only when the model is
 * rebuilt for a new terrain): decode targets, encode buffers, the planner,
 * the fault injector's queue.
 */
#ifndef MCPLAN_LCM_PNODE_H
#define MCPLAN_LCM_PNODE_H

#include "lcm/msg.h"
#include "mcplan/lcm.h"

#endif

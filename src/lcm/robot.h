/* The parts of the messages a robot fills: the portable state in
 * robot_state_t and the terrain as data (platform and box lists) in
 * terrain_t, to and from the library's own types, with the checks a
 * message must pass before anything uses it (same rules as msg.h:
 * accepted whole or rejected with a counted reason).
 */
#ifndef MCPLAN_LCM_ROBOT_H
#define MCPLAN_LCM_ROBOT_H

#include "lcm/msg.h"
#include "mcplan/portable.h"
#include "mcplan/runtime.h"
#include "mcplan/terrain_file.h"

/* Portable state into the message (layout .. fallen; the header, named
 * fields and snapshot are mlcm_state_fill's). Unused array tails are
 * zeroed so the bytes on the wire depend only on the state. */
void mlcm_portable_put(mcplan_robot_state_t *m, const mcp_portable *p);
/* The message's portable state into `p`: MLCM_ACCEPT, MLCM_REJ_DOMAIN
 * for another layout version, MLCM_REJ_VALUE for counts out of range,
 * NaN or infinite values, a negative push time or a `fallen` other than
 * 0 / 1. Whether the counts fit the domain is the domain's import's to
 * say (also MLCM_REJ_VALUE, by the caller). */
int mlcm_portable_get(const mcplan_robot_state_t *m, mcp_portable *p);

/* Terrain lists into the message (counts, lists, zeroed tails). */
void mlcm_terrain_put(mcplan_terrain_t *m, const mtf_terrain *t);
/* The message's lists into `t`, checked as a terrain file's are
 * (mtf_check): MLCM_ACCEPT or MLCM_REJ_VALUE. */
int mlcm_terrain_get(const mcplan_terrain_t *m, mtf_terrain *t);

/* World side: the whole state message for `state` of world `w`: header
 * and named fields, the portable state (always), and the exact snapshot
 * unless `snapshot` is 0 (a robot has none: state_size 0). MCP_OK or an
 * MCP_ERR_* code. */
int mlcm_state_fill_world(mcplan_robot_state_t *m, const mcp_world *w,
                          const void *state, int64_t run_id, int cycle,
                          int64_t terrain_id, int executing, int snapshot);
/* Planner side: the state a message describes, into `scratch` (state_size
 * bytes, aligned). With a snapshot of this build's size (and not
 * `portable_only`) it is mlcm_state_check's; otherwise the portable
 * state is imported through the world (mcp_world_import: what it cannot
 * observe recomputed), then validated, and the named fields must agree
 * with it (position and speed to 1e-9 relative, time to 1 ms). Reasons:
 * another domain or terrain (DOMAIN), a portable state that is malformed
 * or does not import (VALUE), an executing action out of range
 * (ACTION). */
int mlcm_state_check_world(const mcplan_robot_state_t *m, const mcp_world *w,
                           int64_t terrain_id, int portable_only, void *scratch);

#endif

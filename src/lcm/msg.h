/* Messages between the world (mcplan-sim) and the planner (mcplan-planner):
 * filling them from a domain, decoding raw LCM bytes and checking every
 * field before anything acts on it. LCM has no authentication, so each
 * check below is the only thing standing between a stray or hostile
 * publisher and the robot: a message is either accepted whole or rejected
 * with a reason, and the reasons are counted.
 *
 * All structs are lcm-gen's, with fixed-size arrays only, so decoding into
 * a caller-owned struct allocates nothing.
 */
#ifndef MCPLAN_LCM_MSG_H
#define MCPLAN_LCM_MSG_H

#include <stdint.h>

#include "mcplan/domain.h"
#include "mcplan/planner.h"
#include "mcplan_action_cmd_t.h"
#include "mcplan_planner_status_t.h"
#include "mcplan_robot_state_t.h"
#include "mcplan_terrain_t.h"

/* Why a message was dropped. Every check returns MLCM_ACCEPT (0) or one of
 * these, negative like every error in mcplan; the counters (and the status
 * message's rejected[]) are indexed by MLCM_REJ_SLOT(reason), 0 to
 * MLCM_REJ__COUNT - 1, in the wire's order. */
typedef enum mlcm_rej {
  MLCM_REJ_DECODE = -1 - MCPLAN_PLANNER_STATUS_T_REJ_DECODE, /* type, length */
  MLCM_REJ_DOMAIN = -1 - MCPLAN_PLANNER_STATUS_T_REJ_DOMAIN, /* domain,
                                                   layout, terrain, run */
  MLCM_REJ_VALUE = -1 - MCPLAN_PLANNER_STATUS_T_REJ_VALUE,   /* NaN, inf,
                                                                range */
  MLCM_REJ_ACTION = -1 - MCPLAN_PLANNER_STATUS_T_REJ_ACTION, /* index, params */
  MLCM_REJ_CYCLE = -1 - MCPLAN_PLANNER_STATUS_T_REJ_CYCLE    /* past or future */
} mlcm_rej;
#define MLCM_REJ__COUNT MCPLAN_PLANNER_STATUS_T_REJ_COUNT
#define MLCM_REJ_SLOT(reason) (-1 - (int)(reason))
#define MLCM_REJ_OF_SLOT(slot) ((mlcm_rej)(-1 - (slot)))

/* Result of a check: accepted, or one of mlcm_rej. */
#define MLCM_ACCEPT 0

/* The reason's name ("decode", ...; "unknown" for anything else). */
const char *mlcm_rej_name(int reason);

/* A node's lines for its program to show: notes (a run followed, a
 * terrain rebuilt) and, with verbose, one line a cycle (cycle_line 1). The
 * nodes print nothing themselves. */
typedef void (*mlcm_log_fn)(void *user, int cycle_line, const char *text);

/* Default channel names. */
#define MLCM_CH_STATE "MCPLAN_STATE"
#define MLCM_CH_ACTION "MCPLAN_ACTION"
#define MLCM_CH_STATUS "MCPLAN_STATUS"
#define MLCM_CH_TERRAIN "MCPLAN_TERRAIN"

/* Bytes the largest of our messages encodes to (encode buffers). */
int mlcm_msg_max_encoded(void);

/* Fixed-width names (domain, terrain kind): zero-padded, and a name only
 * matches if the field holds exactly it followed by zeros. */
void mlcm_name_put(uint8_t dst[16], const char *s);
int mlcm_name_eq(const uint8_t src[16], const char *s);
/* Copy out as a C string (`out` has 17 bytes); non-printable bytes become
 * '?' so a hostile name cannot reach a terminal. */
void mlcm_name_get(const uint8_t src[16], char out[17]);

/* Wall clock for the utime fields, microseconds since 1970. */
int64_t mlcm_utime_now(void);

/* Raw bytes to struct. Each returns MLCM_ACCEPT, or MLCM_REJ_DECODE when
 * the bytes are not exactly one message of that type (wrong fingerprint,
 * truncated, trailing bytes, a length field out of range). */
int mlcm_state_parse(const void *buf, int len, mcplan_robot_state_t *m);
int mlcm_action_parse(const void *buf, int len, mcplan_action_cmd_t *m);
int mlcm_status_parse(const void *buf, int len, mcplan_planner_status_t *m);
int mlcm_terrain_parse(const void *buf, int len, mcplan_terrain_t *m);

/* State (world side). `state` is d->state_size bytes; named fields come
 * from d->observe, `ground` the ground height under the body (NAN: none). */
int mlcm_state_fill(mcplan_robot_state_t *m, const mcp_domain *d,
                    const void *state, int64_t run_id, int cycle,
                    int64_t terrain_id, int executing, double ground);
/* State (planner side): domain and layout, terrain, finite named fields,
 * executing action, cycle >= 0, the domain's own validate() on the
 * snapshot, which is first copied into `scratch` (state_size bytes,
 * suitably aligned), and named fields equal to what the snapshot shows.
 * On acceptance `scratch` holds the state. */
int mlcm_state_check(const mcplan_robot_state_t *m, const mcp_domain *d,
                     int64_t terrain_id, void *scratch);

/* Action (planner side). */
void mlcm_action_fill(mcplan_action_cmd_t *m, const mcp_domain *d,
                      int64_t run_id, int cycle, int action);
/* Action (world side): for run `run_id`, expected for cycle `cycle`. A
 * cycle before it is MLCM_REJ_CYCLE, after it too (nothing may be queued
 * ahead); the index must be in the table and the parameters must be the
 * ones the world's own table gives for it. */
int mlcm_action_check(const mcplan_action_cmd_t *m, const mcp_domain *d,
                      int64_t run_id, int cycle);

/* Planner-side counters carried in every status message. */
typedef struct mlcm_pcounts {
  int planned, deadline_misses, resent;
  int rejected[MLCM_REJ__COUNT];
  double wall_sum, wall_max; /* s, arrival to publication (not sent) */
  int from_portable;         /* states taken from their portable part, not
                                the snapshot (not sent) */
  int terrains_in_place;     /* terrain messages taken into the model in
                                place (no rebuild, no allocation; not sent) */
  int terrains_rebuilt;      /* ... that needed a new model (not sent) */
} mlcm_pcounts;

/* Status (planner side). `wall` is arrival-to-publication seconds. */
void mlcm_status_fill(mcplan_planner_status_t *m, const mcp_domain *d,
                      const mcp_planner_cfg *cfg, uint64_t seed,
                      int64_t run_id, int cycle, int action,
                      const mcp_cycle_stats *st, double wall, int met,
                      const mlcm_pcounts *counts);
/* Status (world side): finite, in-range statistics for this run's cycle
 * `cycle` (a status for another cycle is MLCM_REJ_CYCLE). */
int mlcm_status_check(const mcplan_planner_status_t *m, const mcp_domain *d,
                      int64_t run_id, int cycle);

#endif

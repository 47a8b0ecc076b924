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
#include "mcplan/lcm.h"
#include "mcplan/planner.h"
#include "mcplan_action_cmd_t.h"
#include "mcplan_planner_status_t.h"
#include "mcplan_robot_state_t.h"
#include "mcplan_robot_state_v2_t.h"
#include "mcplan_terrain_t.h"

/* The reasons a message is dropped (mlcm_rej), the channel names and the
 * counters are public (mcplan/lcm.h); their numbers are the wire's (the
 * REJ_* and FAULT_* constants of planner_status_t), checked here. */
_Static_assert(MLCM_REJ_DECODE == -1 - MCPLAN_PLANNER_STATUS_T_REJ_DECODE &&
                   MLCM_REJ_DOMAIN == -1 - MCPLAN_PLANNER_STATUS_T_REJ_DOMAIN &&
                   MLCM_REJ_VALUE == -1 - MCPLAN_PLANNER_STATUS_T_REJ_VALUE &&
                   MLCM_REJ_ACTION == -1 - MCPLAN_PLANNER_STATUS_T_REJ_ACTION &&
                   MLCM_REJ_CYCLE == -1 - MCPLAN_PLANNER_STATUS_T_REJ_CYCLE &&
                   MLCM_REJ__COUNT == MCPLAN_PLANNER_STATUS_T_REJ_COUNT,
               "mlcm_rej follows planner_status_t REJ_*");
_Static_assert(MLCM_FAULT_DROP == MCPLAN_PLANNER_STATUS_T_FAULT_DROP &&
                   MLCM_FAULT_DELAY == MCPLAN_PLANNER_STATUS_T_FAULT_DELAY &&
                   MLCM_FAULT_DUP == MCPLAN_PLANNER_STATUS_T_FAULT_DUP &&
                   MLCM_FAULT_REORDER == MCPLAN_PLANNER_STATUS_T_FAULT_REORDER &&
                   MLCM_FAULT_OVERFLOW == MCPLAN_PLANNER_STATUS_T_FAULT_OVERFLOW &&
                   MLCM_FAULT__COUNT == MCPLAN_PLANNER_STATUS_T_FAULT_COUNT,
               "mlcm_fault_kind follows planner_status_t FAULT_*");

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
 * truncated, trailing bytes, a length field out of range). A state may
 * also be exactly one message of version 2 (an older sender's, without
 * contact sensing): it is accepted as mlcm_state_from_v2 makes it. */
int mlcm_state_parse(const void *buf, int len, mcplan_robot_state_t *m);
/* A version 2 state as a version 3 one: every field copied, no contact
 * sensing (n_contacts 0, the flags zero). */
void mlcm_state_from_v2(mcplan_robot_state_t *m, const mcplan_robot_state_v2_t *old);
/* And back: a state as a version 2 sender sends it (every field but the
 * contact flags), for tests and for an older planner. */
void mlcm_state_to_v2(mcplan_robot_state_v2_t *old, const mcplan_robot_state_t *m);

/* The feet a state's contact flags can name: mcp_obs's (every domain has
 * two). */
#define MLCM_FEET 2
/* Contact flags into a state: `n` feet of `contact` (0 or NULL: no
 * contact sensing); the unused tail zeroed. */
void mlcm_state_contacts_put(mcplan_robot_state_t *m, const int *contact, int n);
/* The flags a state carries into `felt` (MLCM_FEET entries, zeros when
 * none): MLCM_FEET, 0 (no contact sensing), or MLCM_REJ_VALUE for a
 * count other than those or a flag other than 0 / 1. */
int mlcm_state_contacts_get(const mcplan_robot_state_t *m, int felt[MLCM_FEET]);
int mlcm_action_parse(const void *buf, int len, mcplan_action_cmd_t *m);
int mlcm_status_parse(const void *buf, int len, mcplan_planner_status_t *m);
int mlcm_terrain_parse(const void *buf, int len, mcplan_terrain_t *m);

/* State (world side). `state` is d->state_size bytes; named fields and
 * the contact flags come from d->observe, `ground` the ground height
 * under the body (NAN: none). */
int mlcm_state_fill(mcplan_robot_state_t *m, const mcp_domain *d,
                    const void *state, int64_t run_id, int cycle,
                    int64_t terrain_id, int executing, double ground);
/* A state's fields that neither its snapshot nor its portable part say:
 * the named ones finite, the time, cycle and run id in range, the
 * executing action one of the domain's, the contact flags
 * (mlcm_state_contacts_get). MLCM_ACCEPT or the rejection. Both checks
 * below run it. */
int mlcm_state_check_fields(const mcplan_robot_state_t *m, const mcp_domain *d);
/* State (planner side): domain and layout, terrain, finite named fields,
 * executing action, cycle >= 0, the contact flags
 * (mlcm_state_contacts_get), the domain's own validate() on the
 * snapshot, which is first copied into `scratch` (state_size bytes,
 * suitably aligned), and named fields equal to what the snapshot shows.
 * On acceptance `scratch` holds the state. */
int mlcm_state_check(const mcplan_robot_state_t *m, const mcp_domain *d,
                     int64_t terrain_id, void *scratch);

/* Action (planner side). */
void mlcm_action_fill(mcplan_action_cmd_t *m, const mcp_domain *d,
                      int64_t run_id, int64_t planner_id, int cycle, int action);
/* Action (world side): for run `run_id`, expected for cycle `cycle`. A
 * cycle before it is MLCM_REJ_CYCLE, after it too (nothing may be queued
 * ahead); the index must be in the table and the parameters must be the
 * ones the world's own table gives for it; the planner id positive
 * (MLCM_REJ_VALUE). Which planner the world follows is the world's. */
int mlcm_action_check(const mcplan_action_cmd_t *m, const mcp_domain *d,
                      int64_t run_id, int cycle);

/* Status (planner side). `wall` is arrival-to-publication seconds. */
void mlcm_status_fill(mcplan_planner_status_t *m, const mcp_domain *d,
                      const mcp_planner_cfg *cfg, uint64_t seed,
                      int64_t run_id, int64_t planner_id, int cycle, int action,
                      const mcp_cycle_stats *st, double wall, int met,
                      const mlcm_pcounts *counts);
/* Status (world side): finite, in-range statistics for this run's cycle
 * `cycle` (a status for another cycle is MLCM_REJ_CYCLE). */
int mlcm_status_check(const mcplan_planner_status_t *m, const mcp_domain *d,
                      int64_t run_id, int cycle);

#endif

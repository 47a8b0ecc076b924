/* Faults a network has, injected on receive (--fault-drop, --fault-delay-ms,
 * --fault-dup, --fault-reorder; docs/faults.md): between LCM and a node's
 * message handlers, so the world and the planner can be exercised as a
 * lossy, late, duplicating and reordering network would treat them.
 *
 * A node subscribes through mlcm_fault_subscribe and waits with
 * mlcm_fault_pump instead of lcm_subscribe and mlcm_io_pump. With every
 * fault off (the default) both are the plain calls: nothing is copied or
 * held. With a fault on, each message that arrives is, in this order:
 *   dropped with probability `drop`;
 *   otherwise delivered `delay` s after it arrived (the same delay for
 *   every message, so alone it keeps their order), twice with probability
 *   `dup` (the copy right behind the original), and with probability
 *   `reorder` held back until the next message of its channel has been
 *   delivered (at most MLCM_FAULT_HOLD s: a channel that falls silent
 *   still gets it).
 * Each subscription draws from its own stream (mcp_rng, seeded from
 * `seed` and the subscription's order), three numbers a message whether
 * used or not, so which messages are hit depends only on the seed and the
 * order messages come in on that channel: the same traffic gives the same
 * faults. Held and delayed messages live in a queue of MLCM_FAULT_QUEUE
 * fixed buffers allocated at create; nothing is allocated afterwards. A
 * message that finds the queue full is dropped and counted as overflow.
 */
#ifndef MCPLAN_LCM_FAULT_H
#define MCPLAN_LCM_FAULT_H

#include <stddef.h>
#include <stdint.h>

#include <lcm/lcm.h>

#include "mcplan/lcm.h"

/* Queue slots (messages in flight at once) and subscriptions per node. */
#define MLCM_FAULT_QUEUE 48
#define MLCM_FAULT_SUBS 6
/* The longest a reordered message waits for a successor, s. */
#define MLCM_FAULT_HOLD 1.0

typedef struct mlcm_fault mlcm_fault;

/* The injector for `lcm` (which must outlive it); `stream` keeps two
 * nodes with the same --fault-seed apart (the world and the planner draw
 * from different streams). NULL with a reason on failure (bad
 * probabilities, no memory). */
mlcm_fault *mlcm_fault_create(const mlcm_fault_cfg *cfg, lcm_t *lcm,
                              uint64_t stream, char *why, size_t why_len);
/* Unsubscribes what is still subscribed through it, then frees it. */
void mlcm_fault_free(mlcm_fault *f);

/* lcm_subscribe through the injector (at most MLCM_FAULT_SUBS, also when
 * it injects nothing). */
lcm_subscription_t *mlcm_fault_subscribe(mlcm_fault *f, const char *channel,
                                         lcm_msg_handler_t handler, void *user);
void mlcm_fault_unsubscribe(mlcm_fault *f, lcm_subscription_t *s);

/* As mlcm_io_pump: wait up to `timeout` s for a message (or for a held one
 * to come due), then handle what arrived and deliver what is due. Returns
 * MCP_OK, or MCP_ERR_IO on an LCM error. */
int mlcm_fault_pump(mlcm_fault *f, double timeout);

/* Messages hit so far, by MLCM_FAULT_* (mcplan/lcm.h). */
const int *mlcm_fault_counts(const mlcm_fault *f);
/* Messages held or delayed right now. */
int mlcm_fault_in_flight(const mlcm_fault *f);

#endif

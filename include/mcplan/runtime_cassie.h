/* Runtime, the part in libmcplan-cassie: Cassie's kind of world and the
 * list of every kind, for a program that links that library (MuJoCo).
 * A program opening worlds by name (--domain) hands the list in at start:
 *
 *   mcp_world_use(mcp_world_kinds_cassie());
 *
 * Without that call the list is core's, the planar biped alone, and
 * "cassie" is refused as an unknown domain whatever the link order. */
#ifndef MCPLAN_RUNTIME_CASSIE_H
#define MCPLAN_RUNTIME_CASSIE_H

#include "mcplan/runtime.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const mcp_world_kind mcp_world_kind_cassie;

/* biped2d and cassie, NULL-terminated (static storage). */
const mcp_world_kind *const *mcp_world_kinds_cassie(void);

#ifdef __cplusplus
}
#endif

#endif

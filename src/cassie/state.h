/* Cassie's state snapshot, shared by the domain (domain.c) and its
 * portable form (portable.c). Private to src/cassie/. */
#ifndef CASSIE_STATE_H
#define CASSIE_STATE_H

#include "cassie/control.h"

/* Sizes of models/cassie.xml; a model that differs is refused at init so
 * that the snapshot stays plain fixed-size bytes. The model has no
 * activation states (na == 0), so `act` needs no room. */
enum { CAS_NQ = CAS_PORT_NQ,
       CAS_NV = CAS_PORT_NV,
       CAS_NU = CAS_PORT_NU };

/* One snapshot. Plain bytes: planners memcpy it. */
typedef struct cas_state {
  double time;
  double qpos[CAS_NQ];
  double qvel[CAS_NV];
  double qacc_warmstart[CAS_NV];
  double ctrl[CAS_NU];
  double push[3];   /* external force on the pelvis, N */
  double push_left; /* s it still acts */
  cas_ctrl_state cs;
  int tick; /* timesteps since the last controller update */
  int terminal;
} cas_state;

/* The portable order by names (src/cassie/portable.c): fills w->port_*
 * from the model's joint and actuator names; MCP_ERR_CONFIG when a joint
 * of models/cassie.xml is missing or of another type. */
int cas_portable_map(cas_world *w, char *why, size_t n);
/* models/cassie.xml's standing pose (its key "home") in the portable
 * order. */
extern const double cas_portable_home[CAS_NQ];

#endif

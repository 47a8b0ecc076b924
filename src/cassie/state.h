/* Cassie's state snapshot, shared by the domain (domain.c) and its
 * portable form (portable.c). Private to src/cassie/. */
#ifndef CASSIE_STATE_H
#define CASSIE_STATE_H

#include "cassie/control.h"

/* Sizes of models/cassie.xml; a model that differs is refused at init so
 * that the snapshot stays plain fixed-size bytes. The model has no
 * activation states (na == 0), so `act` needs no room. */
enum { CAS_NQ = 35, CAS_NV = 32, CAS_NU = 10 };

/* One snapshot. Plain bytes: planners memcpy it. */
typedef struct cas_state {
  double time;
  double qpos[CAS_NQ];
  double qvel[CAS_NV];
  double qacc_warmstart[CAS_NV];
  double ctrl[CAS_NU];
  double push[3];        /* external force on the pelvis, N */
  double push_left;      /* s it still acts */
  cas_ctrl_state cs;
  int tick;              /* timesteps since the last controller update */
  int terminal;
} cas_state;

#endif

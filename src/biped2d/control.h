/* The blind-walking controller (private to biped2d). */
#ifndef BIPED2D_CONTROL_H
#define BIPED2D_CONTROL_H

#include "mcplan/biped2d.h"

/* One controller update (every control_div steps): advances the gait clock
 * by control_div steps, updates the controller's memory in `s` and writes
 * the held motor commands s->u (clamped). */
void b2d_control(const b2d_ctx *c, b2d_state *s, const b2d_gait *g);

#endif

/* The blind-walking controller (private to biped2d). */
#ifndef BIPED2D_CONTROL_H
#define BIPED2D_CONTROL_H

#include "biped2d/model.h"
#include "mcplan/biped2d.h"

/* One controller update (every control_div steps): advances the gait clock
 * by control_div steps, updates the controller's memory in `s` and writes
 * the held motor commands s->u (clamped). `ref` holds the legs' directions
 * in s (from b2d_leg_ref). */
void b2d_control(const b2d_ctx *c, b2d_state *s, const b2d_gait *g,
                 const b2d_ref *ref);

#endif

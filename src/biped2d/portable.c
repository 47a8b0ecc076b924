/* biped2d's portable state (include/mcplan/portable.h): the model's
 * generalized coordinates and rates by name, plus the controller's memory,
 * to and from a b2d_state. Everything in a b2d_state has a portable
 * counterpart, so a full export imports back bit-identically; a robot that
 * cannot report the motor commands held between controller updates or the
 * friction model's grip points leaves them out and they are recomputed. */
#include <math.h>
#include <string.h>

#include "mcplan/biped2d.h"
#include "mcplan/portable.h"

static const char *const q_names[B2D_NQ] = {
    "body_x", "body_z", "body_pitch", "foot0_x", "foot0_z", "foot1_x",
    "foot1_z", "leg0_motor_length", "leg0_motor_angle", "leg1_motor_length",
    "leg1_motor_angle"};
static const char *const mem_names[B2D_PORT_MEM_FULL] = {
    "phase", "lift_x0", "lift_x1", "vx_filt", "u_len0",
    "u_ang0", "u_len1", "u_ang1", "grip_x0", "grip_x1"};

const char *b2d_portable_q_name(int k) {
  return k >= 0 && k < B2D_NQ ? q_names[k] : NULL;
}

const char *b2d_portable_mem_name(int k) {
  return k >= 0 && k < B2D_PORT_MEM_FULL ? mem_names[k] : NULL;
}

int b2d_portable_export(const b2d_ctx *c, const b2d_state *s, mcp_portable *p) {
  if (!c || !s || !p) return MCP_ERR_ARG;
  memset(p, 0, sizeof *p);
  p->layout = MCP_PORTABLE_LAYOUT;
  p->t = (double)s->steps * c->prm.dt;
  p->nq = B2D_NQ;
  p->nv = B2D_NQ;
  for (int k = 0; k < B2D_NQ; k++) {
    p->q[k] = s->y[k];
    p->v[k] = s->y[B2D_V(k)];
  }
  p->nmem = B2D_PORT_MEM_FULL;
  const double mem[B2D_PORT_MEM_FULL] = {
      s->phase, s->lift_x[0], s->lift_x[1], s->vx_filt, s->u[0],
      s->u[1], s->u[2], s->u[3], s->grip[0], s->grip[1]};
  memcpy(p->mem, mem, sizeof mem);
  p->fallen = s->fallen != 0;
  return MCP_OK;
}

int b2d_portable_import(const b2d_ctx *c, const mcp_portable *p, b2d_state *s) {
  if (!c || !p || !s) return MCP_ERR_ARG;
  if (p->layout != MCP_PORTABLE_LAYOUT || p->nq != B2D_NQ || p->nv != B2D_NQ ||
      (p->nmem != B2D_PORT_MEM_MIN && p->nmem != B2D_PORT_MEM_U &&
       p->nmem != B2D_PORT_MEM_FULL))
    return MCP_ERR_STATE;
  /* biped2d keeps no pending push in its state. */
  if (p->push[0] != 0 || p->push[1] != 0 || p->push[2] != 0 || p->push_left != 0)
    return MCP_ERR_STATE;
  if (!isfinite(p->t) || p->t < 0 || p->t / c->prm.dt > 9e15) return MCP_ERR_STATE;
  b2d_state n;
  memset(&n, 0, sizeof n);
  for (int k = 0; k < B2D_NQ; k++) {
    n.y[k] = p->q[k];
    n.y[B2D_V(k)] = p->v[k];
  }
  n.steps = (uint64_t)llround(p->t / c->prm.dt);
  n.phase = p->mem[0];
  n.lift_x[0] = p->mem[1];
  n.lift_x[1] = p->mem[2];
  n.vx_filt = p->mem[3];
  /* The held commands: the controller rewrites them at its next update
   * (every control_div steps); left out, they are zero until then. */
  if (p->nmem >= B2D_PORT_MEM_U)
    for (int k = 0; k < 4; k++) n.u[k] = p->mem[4 + k];
  /* The grip points (the friction spring's rest points): left out, each
   * foot grips where it stands. */
  for (int i = 0; i < 2; i++)
    n.grip[i] = p->nmem >= B2D_PORT_MEM_FULL ? p->mem[8 + i]
                                             : n.y[B2D_F0X + 2 * i];
  n.fallen = p->fallen ? 1 : 0;
  /* The domain's own validation of the result (finite, phase in [0, 1),
   * commands within the motor limits, feet off the hip). */
  if (b2d_state_check(c, &n) != MCP_OK) return MCP_ERR_STATE;
  *s = n;
  return MCP_OK;
}

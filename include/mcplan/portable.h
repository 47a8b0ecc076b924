/* The portable robot state: what a robot (or any simulator) can report,
 * in a documented, build-independent form, from which a domain builds its
 * own simulation state.
 *
 * Generalized coordinates q and velocities v in the domain's documented
 * order (docs/lcm.md), the walking controller's memory, and any external
 * push still acting. No pointers, no build-specific layout: the LCM state
 * message carries exactly these fields. Each domain converts with its own
 * pair of calls (b2d_portable_*, cas_portable_*).
 */
#ifndef MCPLAN_PORTABLE_H
#define MCPLAN_PORTABLE_H

#ifdef __cplusplus
extern "C" {
#endif

/* Layout version of every domain's portable state (robot_state_t.layout). */
#define MCP_PORTABLE_LAYOUT 1

#define MCP_PORTABLE_MAX_Q 64
#define MCP_PORTABLE_MAX_V 64
#define MCP_PORTABLE_MAX_MEM 32

typedef struct mcp_portable {
  int layout;                       /* MCP_PORTABLE_LAYOUT */
  double t;                         /* time of the state, s */
  int nq, nv, nmem;                 /* entries used below */
  double q[MCP_PORTABLE_MAX_Q];     /* generalized coordinates, m and rad */
  double v[MCP_PORTABLE_MAX_V];     /* generalized velocities, m/s, rad/s */
  double mem[MCP_PORTABLE_MAX_MEM]; /* controller memory (domain's order) */
  double push[3];                   /* external force on the body, world, N */
  double push_left;                 /* s it still acts (0: none) */
  int fallen;                       /* terminal (fallen) */
} mcp_portable;

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_PORTABLE_H */

#include "lcm/msg.h"

#include <math.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "mcplan/rng.h"

#include "lcm/plan.h"

const char *mlcm_fault_name(int k) {
  static const char *const names[MLCM_FAULT__COUNT] = {
      "dropped", "delayed", "duplicated", "reordered", "overflow"};
  return k >= 0 && k < MLCM_FAULT__COUNT ? names[k] : "unknown";
}

int mlcm_fault_on(const mlcm_fault_cfg *c) {
  return c->drop > 0 || c->dup > 0 || c->reorder > 0 || c->delay > 0;
}

/* An id nobody else is likely to draw: the clocks and the pid mixed. */
int64_t mlcm_draw_id(void) {
  struct timespec a, b;
  clock_gettime(CLOCK_REALTIME, &a);
  clock_gettime(CLOCK_MONOTONIC, &b);
  uint64_t s = (uint64_t)a.tv_sec * 1000000007ULL ^ (uint64_t)a.tv_nsec ^
               ((uint64_t)b.tv_nsec << 20) ^ ((uint64_t)getpid() << 40);
  int64_t id = (int64_t)(mcp_rng_derive(s, 0x6c636d) & 0x7fffffffffffffffULL);
  return id ? id : 1;
}

const char *mlcm_rej_name(int r) {
  switch (r) {
    case MLCM_REJ_DECODE: return "decode";
    case MLCM_REJ_DOMAIN: return "domain";
    case MLCM_REJ_VALUE: return "value";
    case MLCM_REJ_ACTION: return "action";
    case MLCM_REJ_CYCLE: return "cycle";
    default: return "unknown";
  }
}

int mlcm_msg_max_encoded(void) {
  /* Every array is fixed, so the size of a zeroed message is the size of
   * any message of that type. Static: these structs are large. */
  static mcplan_robot_state_t s;
  static mcplan_action_cmd_t a;
  static mcplan_planner_status_t p;
  static mcplan_terrain_t t;
  static mcplan_planner_plan_t pl;
  int n = mcplan_robot_state_t_encoded_size(&s);
  int k = mcplan_action_cmd_t_encoded_size(&a);
  if (k > n) n = k;
  k = mcplan_planner_status_t_encoded_size(&p);
  if (k > n) n = k;
  k = mcplan_terrain_t_encoded_size(&t);
  if (k > n) n = k;
  k = mcplan_planner_plan_t_encoded_size(&pl);
  if (k > n) n = k;
  return n;
}

void mlcm_name_put(uint8_t dst[16], const char *s) {
  memset(dst, 0, 16);
  for (int i = 0; i < 16 && s && s[i]; i++) dst[i] = (uint8_t)s[i];
}

int mlcm_name_eq(const uint8_t src[16], const char *s) {
  size_t n = strlen(s);
  if (n > 16) return 0;
  if (memcmp(src, s, n)) return 0;
  for (size_t i = n; i < 16; i++)
    if (src[i]) return 0;
  return 1;
}

void mlcm_name_get(const uint8_t src[16], char out[17]) {
  int i = 0;
  for (; i < 16 && src[i]; i++)
    out[i] = (src[i] >= 0x20 && src[i] < 0x7f) ? (char)src[i] : '?';
  out[i] = 0;
}

int64_t mlcm_utime_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* A message is exactly one encoded struct: fingerprint, fields, nothing
 * after. lcm-gen's decode checks the fingerprint and bounds. */
#define DECODE_EXACT(type, buf, len, m)               \
  do {                                                \
    if (!(buf) || (len) <= 0) return MLCM_REJ_DECODE; \
    int used_ = type##_decode((buf), 0, (len), (m));  \
    if (used_ != (len)) return MLCM_REJ_DECODE;       \
    return MLCM_ACCEPT;                               \
  } while (0)

_Static_assert(MLCM_FEET == sizeof(((mcp_obs *)0)->contact) / sizeof(int),
               "MLCM_FEET is mcp_obs's number of feet");
_Static_assert(MLCM_FEET <= MCPLAN_ROBOT_STATE_T_MAX_CONTACTS, "the feet fit the message");

/* Version 2's fields, every one of them also version 3's: the scalars
 * copied by value, the arrays whole (the same sizes in both). One list, so
 * the two directions cannot disagree. */
/* Kept as written (clang-format does not keep a layout of macro lists
 * stable). */
// clang-format off
#define STATE_V2_SCALARS(X) \
  X(utime) X(run_id) X(cycle) X(terrain_id) X(t) X(executing) \
  X(x) X(height) X(z) X(pitch) X(vx) \
  X(layout) X(nq) X(nv) X(n_mem) X(push_left) X(fallen) X(state_size)
// clang-format on
#define STATE_V2_ARRAYS(X) X(domain) X(q) X(v) X(mem) X(push) X(state)
#define COPY_SCALAR(f) to->f = from->f;
#define COPY_ARRAY(f)                                                      \
  _Static_assert(sizeof to->f == sizeof from->f, "the same size in both"); \
  memcpy(to->f, from->f, sizeof to->f);

void mlcm_state_from_v2(mcplan_robot_state_t *to, const mcplan_robot_state_v2_t *from) {
  memset(to, 0, sizeof *to);
  STATE_V2_SCALARS(COPY_SCALAR)
  STATE_V2_ARRAYS(COPY_ARRAY)
  to->n_contacts = 0; /* version 2 has no contact sensing */
}

void mlcm_state_to_v2(mcplan_robot_state_v2_t *to, const mcplan_robot_state_t *from) {
  memset(to, 0, sizeof *to);
  STATE_V2_SCALARS(COPY_SCALAR)
  STATE_V2_ARRAYS(COPY_ARRAY)
}
#undef COPY_SCALAR
#undef COPY_ARRAY

/* An older sender's state (version 2, its own fingerprint): decoded into
 * a struct of its own on the stack (about 10 kB, only when the current
 * version did not decode), then copied. */
static __attribute__((noinline)) int state_parse_v2(const void *buf, int len,
                                                    mcplan_robot_state_t *m) {
  mcplan_robot_state_v2_t o;
  if (mcplan_robot_state_v2_t_decode(buf, 0, len, &o) != len) return MLCM_REJ_DECODE;
  mlcm_state_from_v2(m, &o);
  return MLCM_ACCEPT;
}

int mlcm_state_parse(const void *buf, int len, mcplan_robot_state_t *m) {
  if (!buf || len <= 0) return MLCM_REJ_DECODE;
  if (mcplan_robot_state_t_decode(buf, 0, len, m) == len) return MLCM_ACCEPT;
  return state_parse_v2(buf, len, m);
}

void mlcm_state_contacts_put(mcplan_robot_state_t *m, const int *contact, int n) {
  if (!contact || n < 0) n = 0;
  if (n > MCPLAN_ROBOT_STATE_T_MAX_CONTACTS) n = MCPLAN_ROBOT_STATE_T_MAX_CONTACTS;
  memset(m->contact, 0, sizeof m->contact);
  m->n_contacts = (int8_t)n;
  for (int f = 0; f < n; f++) m->contact[f] = contact[f] ? 1 : 0;
}

int mlcm_state_contacts_get(const mcplan_robot_state_t *m, int felt[MLCM_FEET]) {
  for (int f = 0; f < MLCM_FEET; f++) felt[f] = 0;
  if (m->n_contacts != 0 && m->n_contacts != MLCM_FEET) return MLCM_REJ_VALUE;
  for (int f = 0; f < m->n_contacts; f++) {
    if (m->contact[f] != 0 && m->contact[f] != 1) return MLCM_REJ_VALUE;
    felt[f] = m->contact[f];
  }
  return m->n_contacts;
}
int mlcm_action_parse(const void *buf, int len, mcplan_action_cmd_t *m) {
  DECODE_EXACT(mcplan_action_cmd_t, buf, len, m);
}
int mlcm_status_parse(const void *buf, int len, mcplan_planner_status_t *m) {
  DECODE_EXACT(mcplan_planner_status_t, buf, len, m);
}
int mlcm_terrain_parse(const void *buf, int len, mcplan_terrain_t *m) {
  DECODE_EXACT(mcplan_terrain_t, buf, len, m);
}

int mlcm_state_fill(mcplan_robot_state_t *m, const mcp_domain *d,
                    const void *state, int64_t run_id, int cycle,
                    int64_t terrain_id, int executing, double ground) {
  if (d->state_size > sizeof m->state) return MCP_ERR_SIZE;
  mcp_obs o;
  d->observe(d->ctx, state, &o);
  m->utime = mlcm_utime_now();
  m->run_id = run_id;
  m->cycle = cycle;
  mlcm_name_put(m->domain, d->name);
  m->terrain_id = terrain_id;
  m->t = o.t;
  m->executing = (int16_t)executing;
  m->x = o.x;
  m->z = o.z;
  m->height = isfinite(ground) ? o.z - ground : o.z;
  m->pitch = o.pitch;
  m->vx = o.vx;
  mlcm_state_contacts_put(m, o.contact, MLCM_FEET);
  m->state_size = (int32_t)d->state_size;
  memcpy(m->state, state, d->state_size);
  /* Unused tail zeroed: the bytes on the wire depend only on the state. */
  memset(m->state + d->state_size, 0, sizeof m->state - d->state_size);
  return MCP_OK;
}

int mlcm_state_check_fields(const mcplan_robot_state_t *m, const mcp_domain *d) {
  const double named[] = {m->t, m->x, m->height, m->z, m->pitch, m->vx};
  for (size_t i = 0; i < sizeof named / sizeof named[0]; i++)
    if (!isfinite(named[i])) return MLCM_REJ_VALUE;
  if (m->t < 0 || m->cycle < 0 || m->run_id == 0) return MLCM_REJ_VALUE;
  if (m->executing < 0 || m->executing >= d->n_actions) return MLCM_REJ_ACTION;
  int felt[MLCM_FEET];
  if (mlcm_state_contacts_get(m, felt) < 0) return MLCM_REJ_VALUE;
  return MLCM_ACCEPT;
}

int mlcm_state_check(const mcplan_robot_state_t *m, const mcp_domain *d,
                     int64_t terrain_id, void *scratch) {
  if (!mlcm_name_eq(m->domain, d->name) ||
      m->state_size != (int32_t)d->state_size)
    return MLCM_REJ_DOMAIN;
  if (m->terrain_id != terrain_id) return MLCM_REJ_DOMAIN;
  int r = mlcm_state_check_fields(m, d);
  if (r != MLCM_ACCEPT) return r;
  memcpy(scratch, m->state, d->state_size);
  if (d->validate(d->ctx, scratch) != MCP_OK) return MLCM_REJ_VALUE;
  /* The named fields must be the snapshot's own: a message changed on the
   * way (or forged carelessly) disagrees with itself. */
  mcp_obs o;
  d->observe(d->ctx, scratch, &o);
  double own[] = {o.t, o.x, o.z, o.pitch, o.vx};
  double sent[] = {m->t, m->x, m->z, m->pitch, m->vx};
  for (size_t i = 0; i < sizeof own / sizeof own[0]; i++)
    if (fabs(own[i] - sent[i]) > 1e-9 * (1 + fabs(own[i]))) return MLCM_REJ_VALUE;
  return MLCM_ACCEPT;
}

/* What an action and a status start with: zeroed, then who sent it for
 * which cycle of which run, now. */
#define HEAD(m, d, run, id, c)                                     \
  do {                                                             \
    memset(m, 0, sizeof *(m));                                     \
    (m)->utime = mlcm_utime_now();                                 \
    (m)->run_id = (run), (m)->planner_id = (id), (m)->cycle = (c); \
    mlcm_name_put((m)->domain, (d)->name);                         \
  } while (0)

void mlcm_action_fill(mcplan_action_cmd_t *m, const mcp_domain *d,
                      int64_t run_id, int64_t planner_id, int cycle, int action) {
  HEAD(m, d, run_id, planner_id, cycle);
  m->action = (int16_t)action;
  int n = d->action_params ? d->action_params(d->ctx, action, m->params, 8) : 0;
  m->n_params = (int8_t)(n < 0 ? 0 : n);
}

int mlcm_action_check(const mcplan_action_cmd_t *m, const mcp_domain *d,
                      int64_t run_id, int cycle) {
  if (!mlcm_name_eq(m->domain, d->name)) return MLCM_REJ_DOMAIN;
  if (m->run_id != run_id) return MLCM_REJ_DOMAIN;
  if (m->planner_id <= 0) return MLCM_REJ_VALUE;
  if (m->cycle != cycle) return MLCM_REJ_CYCLE;
  if (m->action < 0 || m->action >= d->n_actions) return MLCM_REJ_ACTION;
  if (m->n_params < 0 || m->n_params > 8) return MLCM_REJ_VALUE;
  for (int k = 0; k < m->n_params; k++)
    if (!isfinite(m->params[k])) return MLCM_REJ_VALUE;
  double mine[8] = {0};
  int n = d->action_params ? d->action_params(d->ctx, m->action, mine, 8) : 0;
  if (n != m->n_params) return MLCM_REJ_ACTION;
  for (int k = 0; k < n; k++)
    if (fabs(mine[k] - m->params[k]) > 1e-9 * (1 + fabs(mine[k])))
      return MLCM_REJ_ACTION;
  return MLCM_ACCEPT;
}

void mlcm_status_fill(mcplan_planner_status_t *m, const mcp_domain *d,
                      const mcp_planner_cfg *cfg, uint64_t seed,
                      int64_t run_id, int64_t planner_id, int cycle, int action,
                      const mcp_cycle_stats *st, double wall, int met,
                      const mlcm_pcounts *c) {
  HEAD(m, d, run_id, planner_id, cycle);
  m->planner = (int8_t)cfg->kind;
  m->horizon = cfg->horizon;
  m->budget = cfg->budget;
  m->cp = cfg->cp;
  m->deadline = cfg->deadline;
  m->seed = (int64_t)seed;
  m->action = (int16_t)action;
  m->sim_seconds = st->sim_seconds;
  m->rollouts = st->rollouts;
  m->nodes_used = st->nodes_used;
  m->nodes_free = st->nodes_free;
  m->high_water = st->high_water;
  m->end = (int8_t)st->end;
  m->wall_seconds = wall;
  m->deadline_met = met ? 1 : 0;
  m->best_reward = st->best_reward;
  int len = st->best_len < 0 ? 0 : st->best_len > 64 ? 64
                                                     : st->best_len;
  m->best_len = (int16_t)len;
  for (int k = 0; k < len; k++) m->best_plan[k] = (int16_t)st->best_plan[k];
  m->planned = c->planned;
  m->deadline_misses = c->deadline_misses;
  m->resent = c->resent;
  for (int r = 0; r < MLCM_REJ__COUNT; r++) m->rejected[r] = c->rejected[r];
  m->other_planners = c->other_planners;
  for (int k = 0; k < MLCM_FAULT__COUNT; k++) m->faults[k] = c->faults[k];
}

int mlcm_status_check(const mcplan_planner_status_t *m, const mcp_domain *d,
                      int64_t run_id, int cycle) {
  if (!mlcm_name_eq(m->domain, d->name) || m->run_id != run_id)
    return MLCM_REJ_DOMAIN;
  if (m->cycle != cycle) return MLCM_REJ_CYCLE;
  double v[] = {m->horizon, m->budget, m->cp, m->deadline, m->sim_seconds,
                m->wall_seconds};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
    if (!isfinite(v[i]) || v[i] < 0) return MLCM_REJ_VALUE;
  /* best_reward may be -inf for an empty tree, never NaN. */
  if (isnan(m->best_reward)) return MLCM_REJ_VALUE;
  if (m->planner < 0 || m->planner >= MCP_PLANNER__COUNT || m->end < 0 ||
      m->end >= MCP_END__COUNT || m->rollouts < 0 || m->nodes_used < 0 ||
      m->nodes_free < 0 || m->high_water < 0 || m->best_len < 0 ||
      m->best_len > 64 || (m->deadline_met != 0 && m->deadline_met != 1) ||
      m->planner_id <= 0 || m->other_planners < 0)
    return MLCM_REJ_VALUE;
  for (int k = 0; k < MLCM_FAULT__COUNT; k++)
    if (m->faults[k] < 0) return MLCM_REJ_VALUE;
  if (m->action < 0 || m->action >= d->n_actions) return MLCM_REJ_ACTION;
  for (int k = 0; k < m->best_len; k++)
    if (m->best_plan[k] < 0 || m->best_plan[k] >= d->n_actions)
      return MLCM_REJ_ACTION;
  return MLCM_ACCEPT;
}

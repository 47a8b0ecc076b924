/* A Cassie world on a model no one here wrote (MuJoCo Menagerie's, through
 * tools/mjcf-collision: models/menagerie/), the portable state between it
 * and ours, and the world's model error and in-place terrain hooks
 * (docs/cassie-world-model.md). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <cmocka.h>

#include <mujoco/mujoco.h>

#include "mcplan/cassie.h"
#include "mcplan/portable.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"
#include "mcplan/terrain_file.h"
#include "support/alloc.h"
#include "support/cli.h"

#define OURS "models/cassie.xml"
#define MENAGERIE "models/menagerie/cassie.xml"

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  assert_int_equal(fseek(f, 0, SEEK_END), 0);
  long n = ftell(f);
  rewind(f);
  char *s = malloc((size_t)n + 1);
  assert_non_null(s);
  assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
  s[n] = 0;
  fclose(f);
  return s;
}

static void spit(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fputs(text, f) >= 0, 1);
  fclose(f);
}

/* `s` without [from, to) of the first `a` ... `b` (b included). */
static void cut(char *s, const char *a, const char *b) {
  char *p = strstr(s, a), *q = p ? strstr(p, b) : NULL;
  assert_non_null(q);
  q += strlen(b);
  memmove(p, q, strlen(q) + 1);
}

static int run(const char *cmd) {
  int st = system(cmd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* ---- the tool and the shipped copy ---- */

static void test_tool(void **st) {
  (void)st;
  /* a model that needs two files it does not have: a mesh used directly
   * and through a default class, and a texture */
  spit("build/test-wm-in.xml",
       "<mujoco>\n"
       "  <default><default class=\"vis\"><geom type=\"mesh\" mesh=\"m2\" contype=\"0\" "
       "conaffinity=\"0\"/></default></default>\n"
       "  <asset>\n"
       "    <mesh name=\"m1\" file=\"nowhere1.obj\"/>\n"
       "    <mesh name=\"m2\" file=\"nowhere2.stl\"/>\n"
       "    <texture name=\"t\" type=\"2d\" file=\"nowhere.png\"/>\n"
       "    <material name=\"mat\" texture=\"t\" rgba=\"1 0 0 1\"/>\n"
       "  </asset>\n"
       "  <worldbody>\n"
       "    <!-- kept -->\n"
       "    <geom name=\"floor\" type=\"plane\" size=\"1 1 .1\" material=\"mat\"/>\n"
       "    <body name=\"b\" pos=\"0 0 1\">\n"
       "      <freejoint/>\n"
       "      <inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"1 1 1\"/>\n"
       "      <geom type=\"mesh\" mesh=\"m1\" contype=\"0\" conaffinity=\"0\"/>\n"
       "      <geom class=\"vis\"/>\n"
       "      <geom name=\"ball\" size=\"0.1\"/>\n"
       "    </body>\n"
       "  </worldbody>\n"
       "</mujoco>\n");
  char err[512] = "";
  assert_null(mj_loadXML("build/test-wm-in.xml", NULL, err, sizeof err));
  assert_int_equal(run("python3 tools/mjcf-collision build/test-wm-in.xml build/test-wm-out.xml "
                       "--strict 2>/dev/null"),
                   0);
  mjModel *m = mj_loadXML("build/test-wm-out.xml", NULL, err, sizeof err);
  assert_non_null(m);
  assert_int_equal(m->nmesh, 0);
  assert_int_equal(m->ntex, 0);
  assert_int_equal(m->ngeom, 2); /* the floor and the ball */
  assert_true(mj_name2id(m, mjOBJ_GEOM, "ball") >= 0);
  assert_true(mj_name2id(m, mjOBJ_MATERIAL, "mat") >= 0);
  mj_deleteModel(m);
  char *out = slurp("build/test-wm-out.xml");
  assert_non_null(strstr(out, "<!-- kept -->"));
  assert_non_null(strstr(out, "tools/mjcf-collision"));
  free(out);
  /* a mesh that collides, or carries the mass: said, and refused with
   * --strict (nothing written) */
  char *in = slurp("build/test-wm-in.xml");
  char *p = strstr(in, "<inertial");
  memset(p, ' ', (size_t)(strchr(p, '>') - p + 1));
  spit("build/test-wm-in2.xml", in);
  free(in);
  remove("build/test-wm-out2.xml");
  assert_int_equal(run("python3 tools/mjcf-collision build/test-wm-in2.xml "
                       "build/test-wm-out2.xml --strict 2>/dev/null"),
                   1);
  assert_null(fopen("build/test-wm-out2.xml", "r"));
  assert_int_equal(run("python3 tools/mjcf-collision build/test-wm-in2.xml "
                       "build/test-wm-out2.xml 2>/dev/null"),
                   0);
  /* bad use and bad input */
  assert_int_equal(run("python3 tools/mjcf-collision build/test-wm-in.xml 2>/dev/null"), 2);
  assert_int_equal(run("python3 tools/mjcf-collision build/no-such.xml build/x.xml 2>/dev/null"), 2);
  spit("build/test-wm-bad.xml", "<mujoco><worldbody></mujoco>\n");
  assert_int_equal(run("python3 tools/mjcf-collision build/test-wm-bad.xml build/x.xml 2>/dev/null"), 2);
}

static void test_copy_loads(void **st) {
  (void)st;
  char err[512] = "";
  mjModel *m = mj_loadXML(MENAGERIE, NULL, err, sizeof err);
  assert_non_null(m);
  assert_int_equal(m->nmesh, 0);
  assert_int_equal(m->nq, 35);
  assert_int_equal(m->nv, 32);
  assert_int_equal(m->nu, 10);
  assert_true(mj_name2id(m, mjOBJ_KEY, "home") >= 0);
  assert_int_equal(mj_name2id(m, mjOBJ_GEOM, "floor"), -1); /* the robot file alone */
  assert_true(fabs(m->opt.timestep - 0.0005) < 1e-12);
  mj_deleteModel(m);
  FILE *f = fopen("models/menagerie/LICENSE", "r");
  assert_non_null(f);
  fclose(f);
}

/* ---- a world on it ---- */

static void test_world_opens(void **st) {
  (void)st;
  static cas_world w;
  char why[300] = "";
  assert_int_equal(cas_world_init(&w, MENAGERIE, CAS_TERRAIN_FLAT, 1, why, sizeof why), MCP_OK);
  assert_true(w.foreign);
  assert_non_null(strstr(w.note, "floor"));
  assert_non_null(strstr(w.note, "box"));
  assert_non_null(strstr(w.note, "foot sites"));
  assert_non_null(strstr(w.note, "key 'home'"));
  assert_int_equal(w.n_pool, CAS_MAX_BARRIERS);
  assert_true(w.home_key >= 0 && w.port_identity);
  /* the model's own step and contact time constants, untouched */
  assert_true(fabs(w.m->opt.timestep - 0.0005) < 1e-12);
  assert_true(w.m->opt.collision != mjCOL_PAIR);
  cas_world_free(&w);

  /* its scene brings its own floor: nothing added but boxes and sites */
  assert_int_equal(cas_world_init(&w, "models/menagerie/scene.xml", CAS_TERRAIN_COURSE, 1, why,
                                  sizeof why),
                   MCP_OK);
  assert_null(strstr(w.note, "floor plane"));
  assert_int_equal(w.n_barriers, CAS_COURSE_WALLS);
  cas_world_free(&w);

  /* without a key: the start is computed, the soles on the floor */
  char *text = slurp(MENAGERIE);
  cut(text, "<keyframe>", "</keyframe>");
  spit("build/test-wm-nokey.xml", text);
  free(text);
  assert_int_equal(cas_world_init(&w, "build/test-wm-nokey.xml", CAS_TERRAIN_FLAT, 1,
                                  why, sizeof why),
                   MCP_OK);
  remove("build/test-wm-nokey.xml");
  assert_true(w.home_key < 0);
  assert_non_null(strstr(w.note, "computed"));
  double s[4096 / 8];
  assert_true(cas_state_size() <= sizeof s);
  cas_state_start(&w, s);
  mcp_domain dom;
  cas_domain(&w, &dom);
  mcp_obs o;
  dom.observe(dom.ctx, s, &o);
  assert_true(fabs(o.z - 1.0059301) < 2e-3);
  /* the soles' lowest points on the floor (the foot point is the sole
   * capsule's axis, 2 cm up) */
  assert_true(fabs(o.foot[0][2] - 0.02) < 2e-3 && fabs(o.foot[1][2] - 0.02) < 2e-3);
  /* and it stands on it: the stance foot in contact at once */
  mcp_features f = {0};
  assert_int_equal(cas_advance(&w.ctx0, s, CAS_WALK, 0.01, &f), MCP_OK);
  dom.observe(dom.ctx, s, &o);
  assert_true(o.contact[0]);
  assert_int_equal(cas_advance(&w.ctx0, s, CAS_WALK, 3.0, &f), MCP_OK);
  assert_false(f.terminal);
  cas_world_free(&w);

  /* a file that is no Cassie, or no model at all */
  spit("build/test-wm-ball.xml",
       "<mujoco><worldbody><body><freejoint/><geom size=\"0.1\"/></body></worldbody></mujoco>\n");
  assert_int_equal(cas_world_init(&w, "build/test-wm-ball.xml", CAS_TERRAIN_FLAT, 1, why,
                                  sizeof why),
                   MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "sizes"));
  assert_int_equal(cas_world_init(&w, "build/no-such.xml", CAS_TERRAIN_FLAT, 1, why, sizeof why),
                   MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "no-such.xml"));
}

/* The blind walker on Menagerie's model, 60 s on flat ground. */
static void test_walks_60s(void **st) {
  (void)st;
  static cas_world w;
  char why[300] = "";
  assert_int_equal(cas_world_init(&w, MENAGERIE, CAS_TERRAIN_FLAT, 1, why, sizeof why), MCP_OK);
  double s[4096 / 8];
  cas_state_start(&w, s);
  mcp_features f = {0};
  assert_int_equal(cas_advance(&w.ctx0, s, CAS_WALK, 60.0, &f), MCP_OK);
  assert_false(f.terminal);
  /* 0.6 m/s asked: at least 0.5 m/s on average */
  assert_true(f.progress > 30.0);
  cas_world_free(&w);
}

/* ---- the portable state between the two models ---- */

static void same_portable(const mcp_portable *a, const mcp_portable *b) {
  assert_int_equal(a->nq, b->nq);
  assert_int_equal(a->nv, b->nv);
  assert_int_equal(a->nmem, b->nmem);
  assert_memory_equal(a->q, b->q, sizeof(double) * (size_t)a->nq);
  assert_memory_equal(a->v, b->v, sizeof(double) * (size_t)a->nv);
  assert_memory_equal(a->mem, b->mem, sizeof(double) * (size_t)a->nmem);
  assert_true(a->t == b->t);
}

/* State `in` of `from` carried to `to` as `out` through its portable state
 * (in *sent), which `out` exports again unchanged. */
static void carry(const cas_world *from, const void *in, cas_world *to, void *out,
                  mcp_portable *sent) {
  mcp_portable back;
  assert_int_equal(cas_portable_export(&from->ctx0, in, sent), MCP_OK);
  assert_int_equal(cas_portable_import(&to->ctx0, sent, out), MCP_OK);
  assert_int_equal(cas_portable_export(&to->ctx0, out, &back), MCP_OK);
  same_portable(sent, &back);
}

/* Menagerie's model with its legs in the other order (right first), so
 * that its qpos order differs from ours: the portable state must be
 * mapped by names, not copied. */
static void write_swapped(const char *path) {
  char *t = slurp(MENAGERIE);
  cut(t, "<keyframe>", "</keyframe>");
  char *l = strstr(t, "<body name=\"left-hip-roll\"");
  char *r = strstr(t, "<body name=\"right-hip-roll\"");
  char *wb = strstr(t, "</worldbody>");
  assert_true(l && r && wb && l < r);
  char *pel = NULL; /* the pelvis's closing tag: the last </body> */
  for (char *c = r; (c = strstr(c, "</body>")) != NULL && c < wb; c++) pel = c;
  assert_non_null(pel);
  size_t nl = (size_t)(r - l), nr = (size_t)(pel - r);
  char *sw = malloc(strlen(t) + 1);
  assert_non_null(sw);
  memcpy(sw, t, (size_t)(l - t));
  memcpy(sw + (l - t), r, nr);
  memcpy(sw + (l - t) + nr, l, nl);
  strcpy(sw + (l - t) + nr + nl, pel);
  spit(path, sw);
  free(sw);
  free(t);
}

static void test_portable_both_ways(void **st) {
  (void)st;
  static cas_world ours, theirs, swapped;
  char why[300] = "";
  assert_int_equal(cas_world_init(&ours, OURS, CAS_TERRAIN_FLAT, 1, why, sizeof why), MCP_OK);
  assert_int_equal(cas_world_init(&theirs, MENAGERIE, CAS_TERRAIN_FLAT, 1, why, sizeof why),
                   MCP_OK);
  write_swapped("build/test-wm-swapped.xml");
  int rc = cas_world_init(&swapped, "build/test-wm-swapped.xml", CAS_TERRAIN_FLAT, 1,
                          why, sizeof why);
  remove("build/test-wm-swapped.xml");
  assert_int_equal(rc, MCP_OK);
  assert_true(ours.port_identity && theirs.port_identity);
  assert_false(swapped.port_identity);
  double a[4096 / 8], b[4096 / 8], c[4096 / 8];
  mcp_portable pa, pb, pc;
  mcp_features f = {0};

  /* truth on Menagerie's, walking, to a planner on ours and back */
  cas_state_start(&theirs, a);
  assert_int_equal(cas_advance(&theirs.ctx0, a, CAS_WALK, 2.0, &f), MCP_OK);
  assert_false(f.terminal);
  carry(&theirs, a, &ours, b, &pa);
  /* the planner's model walks on from it */
  mcp_features g = {0};
  assert_int_equal(cas_advance(&ours.ctx0, b, CAS_WALK, 0.6, &g), MCP_OK);
  assert_false(g.terminal);

  /* ours to Menagerie's */
  carry(&ours, b, &theirs, a, &pb);

  /* through a model of another joint order: the same portable state, and
   * the same pose (the left foot where it was) */
  carry(&ours, b, &swapped, c, &pb);
  mcp_domain d1, d2;
  cas_domain(&ours, &d1);
  cas_domain(&swapped, &d2);
  mcp_obs o1, o2;
  d1.observe(d1.ctx, b, &o1);
  d2.observe(d2.ctx, c, &o2);
  for (int l = 0; l < 2; l++)
    for (int i = 0; i < 3; i++) assert_true(fabs(o1.foot[l][i] - o2.foot[l][i]) < 1e-9);
  /* every portable coordinate has the same name in all three */
  for (int vel = 0; vel < 2; vel++)
    for (int k = 0; k < (vel ? CAS_PORT_NV : CAS_PORT_NQ); k++) {
      char n1[64], n2[64], n3[64];
      assert_int_equal(cas_portable_coord_name(&ours, k, vel, n1, sizeof n1), MCP_OK);
      assert_int_equal(cas_portable_coord_name(&theirs, k, vel, n2, sizeof n2), MCP_OK);
      assert_int_equal(cas_portable_coord_name(&swapped, k, vel, n3, sizeof n3), MCP_OK);
      assert_string_equal(n1, n2);
      assert_string_equal(n1, n3);
    }
  mcp_features h = {0};
  assert_int_equal(cas_advance(&swapped.ctx0, c, CAS_WALK, 0.6, &h), MCP_OK);
  assert_false(h.terminal);

  /* a state that is no Cassie's is refused by either */
  pc = pb;
  pc.q[3] = 2; /* no unit quaternion */
  assert_int_equal(cas_portable_import(&theirs.ctx0, &pc, a), MCP_ERR_STATE);
  assert_int_equal(cas_portable_import(&swapped.ctx0, &pc, a), MCP_ERR_STATE);
  cas_world_free(&ours);
  cas_world_free(&theirs);
  cas_world_free(&swapped);
}

/* ---- model error ---- */

static cas_world *cw(mcp_world *w) {
  const cas_ctx *c = mcp_world_domain(w)->ctx;
  return (cas_world *)c->w;
}

/* The scaled parameters of a world, in one array. */
typedef struct params {
  double mass[64], inertia[3 * 64], damp[64], stiff[64], fric[3 * 128], pair[5 * 80];
  int nb, nv, nj, ng, np;
} params;

static void get(const cas_world *w, params *p) {
  const mjModel *m = w->m;
  memset(p, 0, sizeof *p);
  p->nb = m->nbody;
  p->nv = m->nv;
  p->nj = m->njnt;
  p->ng = m->ngeom;
  p->np = w->npair_full;
  assert_true(p->nb <= 64 && p->ng <= 128 && p->np <= 80);
  memcpy(p->mass, m->body_mass, sizeof(double) * (size_t)p->nb);
  memcpy(p->inertia, m->body_inertia, sizeof(double) * 3 * (size_t)p->nb);
  for (int i = 0; i < p->nv; i++) p->damp[i] = w->damping[i] + m->dof_damping[i];
  memcpy(p->stiff, m->jnt_stiffness, sizeof(double) * (size_t)p->nj);
  memcpy(p->fric, m->geom_friction, sizeof(double) * 3 * (size_t)p->ng);
  memcpy(p->pair, m->pair_friction, sizeof(double) * 5 * (size_t)p->np);
}

static void within(const double *a, const double *b, int n, double f, int *changed) {
  for (int i = 0; i < n; i++) {
    if (a[i] == 0) {
      assert_true(b[i] == 0);
      continue;
    }
    double k = b[i] / a[i];
    assert_true(k >= 1 - f - 1e-12 && k <= 1 + f + 1e-12);
    if (k != 1) (*changed)++;
  }
}

static mcp_world *open_cassie(const char *model, const char *terrain) {
  mcp_world_cfg cfg = {"cassie", terrain, 1, model};
  char why[300] = "";
  mcp_world *w = mcp_world_create(&cfg, why, sizeof why);
  if (!w) fprintf(stderr, "%s\n", why);
  assert_non_null(w);
  return w;
}

static void test_perturb(void **st) {
  const char *model = *st; /* OURS or MENAGERIE */
  static params p0, p1, p2, p3;
  const double f = 0.2;
  mcp_world *a = open_cassie(model, "flat"), *b = open_cassie(model, "flat");
  mcp_world *c = open_cassie(model, "flat");
  get(cw(a), &p0);
  char why[200] = "";
  /* f = 0 changes nothing; bad factors are refused */
  assert_int_equal(mcp_world_perturb(a, 0, 7, why, sizeof why), MCP_OK);
  get(cw(a), &p1);
  assert_memory_equal(&p0, &p1, sizeof p0);
  assert_int_equal(cas_world_perturb(cw(a), 0, &(mcp_rng){0}, why, sizeof why), MCP_OK);
  get(cw(a), &p1);
  assert_memory_equal(&p0, &p1, sizeof p0);
  assert_int_equal(mcp_world_perturb(a, -0.1, 7, why, sizeof why), MCP_ERR_ARG);
  assert_int_equal(mcp_world_perturb(a, 0.95, 7, why, sizeof why), MCP_ERR_ARG);
  assert_int_equal(mcp_world_perturb(a, NAN, 7, why, sizeof why), MCP_ERR_ARG);
  get(cw(a), &p1);
  assert_memory_equal(&p0, &p1, sizeof p0);

  /* deterministic by seed, with planner threads brought along */
  assert_int_equal(mcp_world_threads(b, 2), MCP_OK);
  assert_int_equal(mcp_world_perturb(a, f, 7, why, sizeof why), MCP_OK);
  assert_int_equal(mcp_world_perturb(b, f, 7, why, sizeof why), MCP_OK);
  assert_int_equal(mcp_world_perturb(c, f, 8, why, sizeof why), MCP_OK);
  get(cw(a), &p1);
  get(cw(b), &p2);
  get(cw(c), &p3);
  assert_memory_equal(&p1, &p2, sizeof p1);
  assert_memory_not_equal(p1.mass, p3.mass, sizeof p1.mass);
  const mcp_domain *db = mcp_world_domain(b);
  assert_int_equal(db->n_worker_ctx, 1);
  const cas_ctx *x = db->worker_ctx[0];
  assert_memory_equal(x->m->body_mass, cw(b)->m->body_mass, sizeof(double) * (size_t)p2.nb);
  assert_memory_equal(x->m->geom_friction, cw(b)->m->geom_friction,
                      sizeof(double) * 3 * (size_t)p2.ng);

  /* every named parameter within [1-f, 1+f], the inertia with its mass */
  int nm = 0, nd = 0, ns = 0, nf = 0, np = 0, ni = 0;
  within(p0.mass, p1.mass, p0.nb, f, &nm);
  within(p0.inertia, p1.inertia, 3 * p0.nb, f, &ni);
  within(p0.damp, p1.damp, p0.nv, f, &nd);
  within(p0.stiff, p1.stiff, p0.nj, f, &ns);
  within(p0.fric, p1.fric, 3 * p0.ng, f, &nf);
  within(p0.pair, p1.pair, 5 * p0.np, f, &np);
  for (int i = 1; i < p0.nb; i++)
    for (int k = 0; k < 3; k++)
      if (p0.inertia[3 * i + k] > 0)
        assert_true(fabs(p1.inertia[3 * i + k] / p0.inertia[3 * i + k] -
                         p1.mass[i] / p0.mass[i]) < 1e-12);
  assert_true(nm >= 20); /* every link */
  assert_true(nd >= 14); /* the damped joints */
  assert_true(ns == 4);  /* shin and heel springs */
  assert_true(nf >= 2);
  /* and the world still walks with it */
  double s[4096 / 8];
  mcp_world_start(a, s);
  mcp_features g = {0};
  const mcp_domain *da = mcp_world_domain(a);
  assert_int_equal(da->advance(da->ctx, s, CAS_WALK, 3.0, &g), MCP_OK);
  assert_false(g.terminal);
  mcp_world_free(a);
  mcp_world_free(b);
  mcp_world_free(c);
}

/* ---- a new map in place ---- */

static void test_set_terrain(void **st) {
  const char *model = *st; /* OURS or MENAGERIE */
  mcp_world *w = open_cassie(model, "course");
  cas_world *c = cw(w);
  assert_int_equal(c->n_barriers, CAS_COURSE_WALLS);
  assert_int_equal(mcp_world_threads(w, 2), MCP_OK);
  static mtf_terrain t;
  memset(&t, 0, sizeof t);
  t.n_platforms = 1;
  t.platform[0] = (mtf_platform){-5, 200, 0};
  t.n_boxes = 3;
  t.box[0] = (mtf_box){0.0, 0.0, 0.3, 0.1, 0.1, 0.5}; /* where the robot stands */
  t.box[1] = (mtf_box){5.0, 1.0, 0.0, 0.2, 0.3, 0.4};
  t.box[2] = (mtf_box){8.0, -1.0, 0.0, 0.2, 0.3, 0.4};
  double s[4096 / 8];
  mcp_world_start(w, s);
  assert_false(cas_touching_barrier(&c->ctx0, s));
  char why[200] = "";
  test_alloc_counts before = test_alloc_get();
  assert_int_equal(mcp_world_set_terrain(w, &t, why, sizeof why), MCP_OK);
  assert_int_equal(test_alloc_since(before), 0);
  assert_int_equal(c->n_barriers, 3);
  int g = c->barrier_geom0;
  assert_true(c->m->geom_pos[3 * g + 0] == 0.0 && c->m->geom_pos[3 * g + 2] == 0.5);
  assert_true(fabs(c->m->geom_quat[4 * g + 3] - sin(0.15)) < 1e-15);
  assert_true(c->m->geom_conaffinity[g] != 0 || c->m->geom_contype[g] != 0);
  /* slots the course used beyond the new list stop colliding */
  assert_int_equal(c->m->geom_contype[g + 5] | c->m->geom_conaffinity[g + 5], 0);
  /* the planner threads' copies too */
  const cas_ctx *x = mcp_world_domain(w)->worker_ctx[0];
  assert_memory_equal(x->m->geom_pos + 3 * g, c->m->geom_pos + 3 * g, 9 * sizeof(double));
  /* the box at the robot is touched; moved away, it is not */
  assert_true(cas_touching_barrier(&c->ctx0, s));
  t.box[0].x = 3.0;
  before = test_alloc_get();
  assert_int_equal(mcp_world_set_terrain(w, &t, why, sizeof why), MCP_OK);
  assert_int_equal(test_alloc_since(before), 0);
  assert_false(cas_touching_barrier(&c->ctx0, s));
  mcp_features f = {0};
  const mcp_domain *d = mcp_world_domain(w);
  assert_int_equal(d->advance(d->ctx, s, CAS_WALK, 1.0, &f), MCP_OK);
  assert_false(f.terminal);
  /* the terrain as lists says so */
  static mtf_terrain back;
  assert_int_equal(mcp_world_terrain_data(w, &back), MCP_OK);
  assert_int_equal(back.n_boxes, 3);
  assert_true(back.box[0].x == 3.0);

  /* bad input: refused, named, the world as it was */
  t.n_boxes = CAS_MAX_BARRIERS + 1;
  for (int i = 0; i < t.n_boxes; i++) t.box[i] = (mtf_box){10.0 + i, 0, 0, 0.1, 0.1, 0.1};
  assert_int_equal(mcp_world_set_terrain(w, &t, why, sizeof why), MCP_ERR_SIZE);
  assert_non_null(strstr(why, "64"));
  assert_int_equal(c->n_barriers, 3);
  t.n_boxes = 1;
  t.platform[0].z = 0.1;
  assert_int_equal(mcp_world_set_terrain(w, &t, why, sizeof why), MCP_ERR_ARG);
  assert_non_null(strstr(why, "platform 0"));
  t.platform[0].z = 0;
  t.box[0].hx = -1;
  assert_true(mcp_world_set_terrain(w, &t, why, sizeof why) != MCP_OK);
  assert_int_equal(c->n_barriers, 3);
  cas_barrier nan_box = {NAN, 0, 0.1, 0.1, 0.1, 0};
  assert_int_equal(cas_world_set_boxes(c, &nan_box, 1, why, sizeof why), MCP_ERR_ARG);
  assert_int_equal(cas_world_set_boxes(c, NULL, 1, why, sizeof why), MCP_ERR_ARG);
  assert_int_equal(mcp_world_set_terrain(w, NULL, why, sizeof why), MCP_ERR_ARG);
  assert_int_equal(c->n_barriers, 3);
  mcp_world_free(w);
}

/* mcplan-sim --world-model: refused where it cannot mean anything (the
 * run itself is tools/cassie-world-model-lcm.sh, over LCM). */
static void test_sim_flag(void **st) {
  (void)st;
  cli_expect("mcplan-sim", "--world-model " MENAGERIE, 2, "only --domain cassie", NULL);
  cli_expect("mcplan-sim", "--domain cassie --world-model " MENAGERIE, 2, "needs --robot", NULL);
  cli_expect("mcplan-sim", "--domain cassie --robot --world-model", 2,
             "--world-model needs a value", NULL);
}

int main(void) {
  mcp_world_use(mcp_world_kinds_cassie()); /* worlds by name: every kind linked */
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tool),
      cmocka_unit_test(test_copy_loads),
      cmocka_unit_test(test_world_opens),
      cmocka_unit_test(test_portable_both_ways),
      {"test_perturb_ours", test_perturb, NULL, NULL, (void *)OURS},
      {"test_perturb_menagerie", test_perturb, NULL, NULL, (void *)MENAGERIE},
      {"test_set_terrain_ours", test_set_terrain, NULL, NULL, (void *)OURS},
      {"test_set_terrain_menagerie", test_set_terrain, NULL, NULL, (void *)MENAGERIE},
      cmocka_unit_test(test_walks_60s),
      cmocka_unit_test(test_sim_flag),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

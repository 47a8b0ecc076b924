/* MuJoCo's own renderer, offscreen, for frames of Cassie runs: a hidden GLFW
 * window gives the OpenGL context, and a view draws the pose of a state
 * copied into its own model and data (never the simulation's), with the
 * planned path and the terrain as extra geoms. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "mcplan/cassie.h"
#include "mcplan/frames.h"

/* Mesa's drivers keep a few small allocations to the end of the process
 * and are unloaded by then, so LeakSanitizer reports them from an unknown
 * module and no suppression can name them. What the driver allocates
 * while it is being called is not checked; everything else still is. */
#ifdef __SANITIZE_ADDRESS__
#include <sanitizer/lsan_interface.h>
#define DRIVER(call)  \
  do {                \
    __lsan_disable(); \
    call;             \
    __lsan_enable();  \
  } while (0)
#else
#define DRIVER(call) \
  do {               \
    call;            \
  } while (0)
#endif

static GLFWwindow *gl_window;
static char gl_error[256];

static void on_glfw_error(int code, const char *msg) {
  snprintf(gl_error, sizeof gl_error, "GLFW error %d: %s", code, msg);
}

int frm_gl_open(char *why, size_t n) {
  if (gl_window) return 0;
  gl_error[0] = 0;
  glfwSetErrorCallback(on_glfw_error);
  int ok;
  DRIVER(ok = glfwInit());
  if (!ok) {
    snprintf(why, n, "cannot start GLFW (%s)", gl_error[0] ? gl_error : "no reason given");
    return -1;
  }
  /* Nothing is shown: MuJoCo draws into its own offscreen framebuffer,
   * the window only carries the context. */
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_FALSE);
  DRIVER(gl_window = glfwCreateWindow(64, 64, "mcplan-frames", NULL, NULL));
  if (!gl_window) {
    snprintf(why, n, "cannot make an OpenGL context (%s)",
             gl_error[0] ? gl_error : "no reason given");
    DRIVER(glfwTerminate());
    return -1;
  }
  DRIVER(glfwMakeContextCurrent(gl_window));
  return 0;
}

void frm_gl_close(void) {
  if (!gl_window) return;
  DRIVER(glfwDestroyWindow(gl_window); glfwTerminate());
  gl_window = NULL;
}

void frm_look_default(frm_look *l) {
  l->azimuth = 50;
  l->elevation = -35;
  l->distance = 4.5;
  l->ahead = 0.8;
  l->robot = 1;
  l->grid = 1;
}

int frm_view_init(frm_view *v, const mjModel *world_model, int width,
                  int height, char *why, size_t n) {
  memset(v, 0, sizeof *v);
  if (width < 16 || height < 16 || width > 4096 || height > 4096) {
    snprintf(why, n, "frame size %dx%d out of range (16..4096)", width, height);
    return -1;
  }
  v->width = width;
  v->height = height;
  /* The copy carries the course as placed in the world's model; the
   * offscreen buffer is sized here, before the context is made. */
  v->m = mj_copyModel(NULL, world_model);
  v->d = v->m ? mj_makeData(v->m) : NULL;
  v->rgb = malloc((size_t)width * (size_t)height * 3);
  v->scratch = malloc((size_t)width * (size_t)height * 3);
  if (!v->d || !v->rgb || !v->scratch) {
    snprintf(why, n, "out of memory");
    frm_view_free(v);
    return -1;
  }
  v->m->vis.global.offwidth = width;
  v->m->vis.global.offheight = height;
  /* The model lights from straight above only; a brighter headlight shows
   * the barriers' faces. */
  v->m->vis.headlight.ambient[0] = v->m->vis.headlight.ambient[1] =
      v->m->vis.headlight.ambient[2] = 0.25f;
  v->m->vis.headlight.diffuse[0] = v->m->vis.headlight.diffuse[1] =
      v->m->vis.headlight.diffuse[2] = 0.55f;
  mjv_defaultCamera(&v->cam);
  mjv_defaultOption(&v->opt);
  /* A collision-only copy of a model (tools/mjcf-collision: the visual
   * meshes dropped) may keep the robot only in geom group 3, which MuJoCo
   * hides by default (Menagerie's "collision" class): draw group 3 when
   * no geom of the robot (a body under a jointed root: not the floor nor
   * the obstacles) is in the groups shown. */
  int shown = 0;
  for (int g = 0; g < v->m->ngeom; g++) {
    int b = v->m->geom_bodyid[g], grp = v->m->geom_group[g];
    if (b > 0 && v->m->body_jntnum[v->m->body_rootid[b]] > 0 && grp >= 0 && grp < 3 &&
        v->opt.geomgroup[grp])
      shown++;
  }
  if (!shown) v->opt.geomgroup[3] = 1;
  mjv_defaultScene(&v->scn);
  mjr_defaultContext(&v->con);
  mjv_makeScene(v->m, &v->scn, 2000);
  DRIVER(mjr_makeContext(v->m, &v->con, mjFONTSCALE_100);
         mjr_setBuffer(mjFB_OFFSCREEN, &v->con));
  if (v->con.currentBuffer != mjFB_OFFSCREEN || v->con.offWidth < width ||
      v->con.offHeight < height) {
    snprintf(why, n, "no offscreen framebuffer of %dx%d", width, height);
    frm_view_free(v);
    return -1;
  }
  return 0;
}

void frm_view_free(frm_view *v) {
  if (v->m) {
    DRIVER(mjr_freeContext(&v->con));
    mjv_freeScene(&v->scn);
  }
  if (v->d) mj_deleteData(v->d);
  if (v->m) mj_deleteModel(v->m);
  free(v->rgb);
  free(v->scratch);
  memset(v, 0, sizeof *v);
}

/* A decorative geom appended to the scene, if there is room. */
static mjvGeom *scene_add(mjvScene *scn, const float rgba[4]) {
  if (scn->ngeom >= scn->maxgeom) return NULL;
  mjvGeom *g = scn->geoms + scn->ngeom++;
  mjv_initGeom(g, mjGEOM_BOX, NULL, NULL, NULL, rgba);
  g->category = mjCAT_DECOR;
  g->objtype = mjOBJ_UNKNOWN;
  g->objid = -1;
  return g;
}

/* The floor is one flat colour; lines every metre show where and how far
 * the robot went. */
static void add_grid(mjvScene *scn, double cx, double cy, double half) {
  static const float rgba[4] = {0.42f, 0.52f, 0.62f, 1};
  double x0 = floor(cx - half), x1 = ceil(cx + half);
  double y0 = floor(cy - half), y1 = ceil(cy + half);
  for (double x = x0; x <= x1; x += 1) {
    mjvGeom *g = scene_add(scn, rgba);
    if (g) mjv_makeConnector(g, mjGEOM_CAPSULE, 0.01, x, y0, 0, x, y1, 0);
  }
  for (double y = y0; y <= y1; y += 1) {
    mjvGeom *g = scene_add(scn, rgba);
    if (g) mjv_makeConnector(g, mjGEOM_CAPSULE, 0.01, x0, y, 0, x1, y, 0);
  }
}

static void add_path(mjvScene *scn, const double *xy, int n) {
  static const float rgba[4] = {0.98f, 0.78f, 0.12f, 1};
  for (int i = 1; i < n; i++) {
    mjvGeom *g = scene_add(scn, rgba);
    if (g)
      mjv_makeConnector(g, mjGEOM_CAPSULE, 0.025, xy[2 * i - 2], xy[2 * i - 1],
                        0.01, xy[2 * i], xy[2 * i + 1], 0.01);
  }
}

int frm_view_render(frm_view *v, const frm_look *look, const double *qpos,
                    const double *path_xy, int n_path, const char *label) {
  mjModel *m = v->m;
  mjData *d = v->d;
  memcpy(d->qpos, qpos, sizeof(mjtNum) * (size_t)m->nq);
  mju_zero(d->qvel, m->nv);
  mj_fwdPosition(m, d);

  v->cam.type = mjCAMERA_FREE;
  v->cam.lookat[0] = qpos[0] + look->ahead;
  v->cam.lookat[1] = qpos[1];
  v->cam.lookat[2] = 0.6;
  v->cam.distance = look->distance;
  v->cam.azimuth = look->azimuth;
  v->cam.elevation = look->elevation;
  mjv_updateScene(m, d, &v->opt, NULL, &v->cam,
                  look->robot ? mjCAT_ALL : mjCAT_STATIC, &v->scn);
  if (look->grid) add_grid(&v->scn, qpos[0], qpos[1], 8);
  if (path_xy) add_path(&v->scn, path_xy, n_path);

  DRIVER(mjr_setBuffer(mjFB_OFFSCREEN, &v->con));
  if (v->con.currentBuffer != mjFB_OFFSCREEN) return -1;
  mjrRect vp = {0, 0, v->width, v->height};
  DRIVER(mjr_render(vp, &v->scn, &v->con);
         if (label) mjr_overlay(mjFONT_BIG, mjGRID_TOPLEFT, vp, label, NULL, &v->con);
         mjr_readPixels(v->scratch, NULL, vp, &v->con));
  size_t row = (size_t)v->width * 3;
  for (int r = 0; r < v->height; r++)
    memcpy(v->rgb + row * (size_t)r, v->scratch + row * (size_t)(v->height - 1 - r), row);
  return 0;
}

const double *frm_cassie_qpos(const mcp_domain *dom, const void *state,
                              mcp_obs *obs) {
  const cas_ctx *c = dom->ctx;
  dom->observe(dom->ctx, state, obs);
  return c->d->qpos;
}

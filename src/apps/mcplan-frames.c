/* mcplan-frames: a contact sheet of a Cassie run, rendered offscreen by
 * MuJoCo (src/frames/, include/mcplan/frames.h). It replays the actions of an mcplan-run trace
 * (--trace) with the same world flags, checks at every cycle that the
 * replayed state is the traced one, and draws evenly spaced moments of the
 * run, the simulated time in each frame's corner, into one PNG. Needs an X
 * display (run it under xvfb-run -a); see mk/frames.mk. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/cassie.h"
#include "mcplan/opts.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"
#include "mcplan/frames.h"
#include "mcplan/runtime_cassie.h"

enum { MAX_ROWS = 20000,
       MAX_FRAMES = 24 };

typedef struct args {
  const char *replay, *out;
  long frames, columns, width, height;
  frm_look look;
} args;

static void usage(FILE *f) {
  fprintf(f,
          "usage: mcplan-frames --replay RUN.csv --out SHEET.png [flags]\n"
          "Replays an mcplan-run Cassie trace (give the run's --terrain-seed,\n"
          "--seed, --noise) and renders frames of it with MuJoCo, offscreen.\n"
          "  --frames N        frames, evenly spaced over the run (6)\n"
          "  --columns C       frames per row of the sheet (3)\n"
          "  --size WxH        pixels of one frame (480x360)\n"
          "  --azimuth DEG     camera direction, 0 = from behind (50)\n"
          "  --elevation DEG   camera pitch, negative looks down (-35)\n"
          "  --distance M      camera distance (4.5)\n\n%s",
          mcp_opts_usage());
}

/* This program's own flags; 1 if argv[*i] was one, 0 if not, MCP_ERR_ARG if bad. */
static int parse_own(void *user, int argc, char **argv, int *i, char *err, size_t n) {
  args *a = user;
  const char *f = argv[*i];
  static const char *const own[] = {"--replay", "--out", "--frames", "--columns",
                                    "--size", "--azimuth", "--elevation",
                                    "--distance", NULL};
  int k = 0;
  while (own[k] && strcmp(f, own[k])) k++;
  if (!own[k]) return 0;
  snprintf(err, n, "%s needs a valid value (see --help)", f);
  if (*i + 1 >= argc) return MCP_ERR_ARG;
  const char *v = argv[++*i];
  switch (k) {
    case 0: a->replay = v; return 1;
    case 1: a->out = v; return 1;
    case 2: return mcp_opts_int(v, 1, MAX_FRAMES, &a->frames) ? MCP_ERR_ARG : 1;
    case 3: return mcp_opts_int(v, 1, MAX_FRAMES, &a->columns) ? MCP_ERR_ARG : 1;
    case 4: {
      char w[16], h[16];
      if (sscanf(v, "%15[0-9]x%15[0-9]", w, h) != 2) return MCP_ERR_ARG;
      return mcp_opts_int(w, 16, 4096, &a->width) || mcp_opts_int(h, 16, 4096, &a->height)
                 ? MCP_ERR_ARG
                 : 1;
    }
    case 5: return mcp_opts_double(v, -360, 360, &a->look.azimuth) ? MCP_ERR_ARG : 1;
    case 6: return mcp_opts_double(v, -89, 89, &a->look.elevation) ? MCP_ERR_ARG : 1;
    default: return mcp_opts_double(v, 0.5, 50, &a->look.distance) ? MCP_ERR_ARG : 1;
  }
}

/* MuJoCo's own fatal-error handler waits for Enter, which would hang a
 * make or test run. */
static void on_mujoco_error(const char *msg) {
  fprintf(stderr, "mcplan-frames: MuJoCo error: %s\n", msg);
  exit(1);
}

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-frames");
  mcp_world_use(mcp_world_kinds_cassie()); /* --domain: every kind linked */
  mcp_opts o;
  mcp_opts_default(&o);
  o.world.domain = "cassie";
  args a = {.frames = 6, .columns = 3, .width = 480, .height = 360};
  frm_look_default(&a.look);
  char err[512];
  if (mcp_opts_parse(&o, parse_own, &a, argc, argv, err, sizeof err)) {
    fprintf(stderr, "mcplan-frames: %s\n", err);
    return 2;
  }
  if (o.help) {
    usage(stdout);
    return 0;
  }
  if (!a.replay || !a.out || strcmp(o.world.domain, "cassie")) {
    fprintf(stderr, "mcplan-frames: needs --replay and --out, and the cassie domain\n");
    return 2;
  }
  mcp_world *world = mcp_opts_world_open(&o, err, sizeof err);
  if (!world) {
    fprintf(stderr, "mcplan-frames: %s\n", err);
    return 2;
  }
  const mcp_domain *dom = mcp_world_domain(world);
  FILE *tf = fopen(a.replay, "r");
  frm_row *rows = malloc(sizeof *rows * MAX_ROWS);
  int n = tf && rows ? frm_trace_read(tf, dom, rows, MAX_ROWS, err, sizeof err) : -1;
  if (tf) fclose(tf);
  if (n <= 0) {
    fprintf(stderr, "mcplan-frames: %s: %s\n", a.replay,
            !tf ? "cannot read it" : n == 0 ? "no cycles"
                                            : err);
    return 2;
  }

  /* Frames at cycle boundaries 0..n, the last being the end of the run. */
  int nf = (int)a.frames, at[MAX_FRAMES];
  for (int f = 0; f < nf; f++) at[f] = nf == 1 ? n : (int)((long)f * n / (nf - 1));
  const mjModel *m = ((const cas_ctx *)dom->ctx)->m;
  double *qpos = malloc(sizeof(double) * (size_t)m->nq * (size_t)nf);
  double *times = malloc(sizeof(double) * (size_t)nf);
  double *path = malloc(sizeof(double) * 2 * (size_t)(n + 1));
  void *state = malloc(dom->state_size);
  if (!qpos || !times || !path || !state) {
    fprintf(stderr, "mcplan-frames: out of memory\n");
    return 1;
  }

  /* The replay: the world stepped exactly as mcplan-run's episode did
   * (same noise stream), checked against every traced cycle start. */
  mcp_world_start(world, state);
  mcp_rng noise;
  mcp_rng_seed(&noise, o.episode.noise_seed);
  mcp_features acc = {0};
  int f = 0;
  for (int k = 0; k <= n; k++) {
    mcp_obs obs;
    const double *q = frm_cassie_qpos(dom, state, &obs);
    path[2 * k] = obs.x;
    path[2 * k + 1] = obs.y;
    if (k < n && frm_row_differs(&rows[k], &obs)) {
      fprintf(stderr,
              "mcplan-frames: replay differs from %s at cycle %d (t %.4f): x %.6f y %.6f "
              "z %.6f here, x %.6f y %.6f z %.6f traced; were the same world flags given?\n",
              a.replay, k, obs.t, obs.x, obs.y, obs.z, rows[k].x, rows[k].y, rows[k].z);
      return 1;
    }
    while (f < nf && at[f] == k) {
      memcpy(qpos + (size_t)m->nq * (size_t)f, q, sizeof(double) * (size_t)m->nq);
      times[f++] = obs.t;
    }
    if (k == n) break;
    if (acc.terminal) {
      fprintf(stderr, "mcplan-frames: the replay ended at cycle %d, the trace goes on\n", k);
      return 1;
    }
    int rc = mcp_world_cycle(world, state, rows[k].action, o.episode.noise, &noise,
                             &acc, 0, NULL, NULL);
    if (rc) {
      fprintf(stderr, "mcplan-frames: cycle %d: %s\n", k, mcp_strerror(rc));
      return 1;
    }
  }
  printf("mcplan-frames: replayed %d cycles of %s, each as traced; %s at %.2f s\n", n,
         a.replay, acc.terminal ? "fell" : "walking", acc.time);

  mju_user_error = on_mujoco_error;
  if (frm_gl_open(err, sizeof err)) {
    fprintf(stderr, "mcplan-frames: %s (no display? run under xvfb-run -a)\n", err);
    return 3;
  }
  frm_view v;
  int w = (int)a.width, h = (int)a.height;
  if (frm_view_init(&v, m, w, h, err, sizeof err)) {
    fprintf(stderr, "mcplan-frames: %s\n", err);
    return 3;
  }
  /* The sheet: frames in rows of `columns`, a white gap around each. */
  const int gap = 6;
  int cols = (int)a.columns < nf ? (int)a.columns : nf;
  int lines = (nf + cols - 1) / cols;
  int sw = cols * (w + gap) + gap, sh = lines * (h + gap) + gap;
  unsigned char *sheet = malloc((size_t)sw * (size_t)sh * 3);
  if (!sheet) return 1;
  memset(sheet, 255, (size_t)sw * (size_t)sh * 3);
  for (f = 0; f < nf; f++) {
    char label[64];
    snprintf(label, sizeof label, "t = %.1f s", times[f]);
    if (frm_view_render(&v, &a.look, qpos + (size_t)m->nq * (size_t)f, path, at[f] + 1,
                        label)) {
      fprintf(stderr, "mcplan-frames: rendering failed\n");
      return 3;
    }
    int x0 = gap + (f % cols) * (w + gap), y0 = gap + (f / cols) * (h + gap);
    for (int r = 0; r < h; r++)
      memcpy(sheet + ((size_t)(y0 + r) * (size_t)sw + (size_t)x0) * 3,
             v.rgb + (size_t)r * (size_t)w * 3, (size_t)w * 3);
  }
  FILE *out = fopen(a.out, "wb");
  if (!out || frm_png_write(out, sheet, sw, sh) || fclose(out)) {
    fprintf(stderr, "mcplan-frames: cannot write %s\n", a.out);
    return 1;
  }
  printf("mcplan-frames: wrote %s (%dx%d, %d frames of %dx%d)\n", a.out, sw, sh, nf, w, h);
  frm_view_free(&v);
  frm_gl_close();
  free(sheet);
  free(state);
  free(path);
  free(times);
  free(qpos);
  free(rows);
  mcp_world_free(world);
  return 0;
}

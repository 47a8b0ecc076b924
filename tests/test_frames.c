/* Frames rendered offscreen by MuJoCo (src/frames/, src/apps/mcplan-frames.c):
 * the PNG writer, the trace replay, and real frames under a display.
 *
 * Without a usable $DISPLAY the binary starts itself again under
 * `xvfb-run -a` (a private X server). Frames are then required: a failure
 * to make an OpenGL context there is a failed test. Only when no display
 * can be made at all (none usable, no xvfb-run) are the frame tests
 * skipped, saying so. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include <zlib.h>

#include "mcplan/frames.h"
#include "mcplan/cassie.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"
#include "support/cli.h"
#include "support/skip.h"

/* Set by this binary before it execs xvfb-run: the display is ours. */
#define OWN_XVFB "MCPLAN_TEST_FRAMES_XVFB"

static int gl_ready;
static char gl_why[256];

static unsigned rd32(const unsigned char *p) {
  return (unsigned)p[0] << 24 | (unsigned)p[1] << 16 | (unsigned)p[2] << 8 | p[3];
}

/* Decode the kind of PNG frm_png_write makes (one IDAT, RGB 8-bit,
 * unfiltered rows), checking every CRC. Returns a malloc'd RGB buffer. */
static unsigned char *png_decode(const unsigned char *png, size_t len, int *w, int *h) {
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (len < 8 || memcmp(png, sig, 8)) return NULL;
  size_t at = 8;
  unsigned char *rgb = NULL;
  int seen_end = 0;
  while (at + 12 <= len && !seen_end) {
    unsigned n = rd32(png + at);
    const unsigned char *type = png + at + 4, *data = png + at + 8;
    if (at + 12 + n > len) break;
    assert_int_equal(rd32(data + n), (unsigned)crc32(crc32(0L, type, 4), data, n));
    if (!memcmp(type, "IHDR", 4)) {
      *w = (int)rd32(data);
      *h = (int)rd32(data + 4);
      assert_int_equal(data[8], 8);
      assert_int_equal(data[9], 2);
    } else if (!memcmp(type, "IDAT", 4)) {
      size_t row = (size_t)*w * 3;
      uLongf raw_len = (uLongf)((row + 1) * (size_t)*h);
      unsigned char *raw = malloc(raw_len);
      assert_non_null(raw);
      assert_int_equal(uncompress(raw, &raw_len, data, n), Z_OK);
      assert_int_equal(raw_len, (row + 1) * (size_t)*h);
      rgb = malloc(row * (size_t)*h);
      assert_non_null(rgb);
      for (int r = 0; r < *h; r++) {
        assert_int_equal(raw[(row + 1) * (size_t)r], 0);
        memcpy(rgb + row * (size_t)r, raw + (row + 1) * (size_t)r + 1, row);
      }
      free(raw);
    } else if (!memcmp(type, "IEND", 4)) {
      seen_end = 1;
    }
    at += 12 + n;
  }
  if (!seen_end) {
    free(rgb);
    return NULL;
  }
  return rgb;
}

static unsigned char *read_all(FILE *f, size_t *len) {
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  rewind(f);
  unsigned char *b = malloc((size_t)n + 1);
  assert_non_null(b);
  assert_int_equal(fread(b, 1, (size_t)n, f), (size_t)n);
  *len = (size_t)n;
  return b;
}

static void png_roundtrip(void **st) {
  (void)st;
  enum { W = 7,
         H = 5 };
  unsigned char img[W * H * 3];
  for (int i = 0; i < W * H * 3; i++) img[i] = (unsigned char)(i * 37 + 11);
  FILE *f = tmpfile();
  assert_non_null(f);
  assert_int_equal(frm_png_write(f, img, W, H), 0);
  size_t len;
  unsigned char *png = read_all(f, &len);
  fclose(f);
  int w = 0, h = 0;
  unsigned char *back = png_decode(png, len, &w, &h);
  assert_non_null(back);
  assert_int_equal(w, W);
  assert_int_equal(h, H);
  assert_memory_equal(back, img, sizeof img);
  free(back);
  free(png);
  assert_int_equal(frm_png_write(NULL, img, W, H), -1);
  assert_int_equal(frm_png_write(stdout, img, 0, H), -1);
}

/* A short planned run, traced by mcplan-run, shared by the tests below. */
#define RUN_FLAGS                                            \
  "--domain cassie --planner mcds --horizon 1.2 --budget 3 " \
  "--terrain-seed 1 --seed 3 --duration 1.5"
static char trace_path[] = "/tmp/mcplan-test-frames-XXXXXX";

static int make_trace(void **st) {
  (void)st;
  int fd = mkstemp(trace_path);
  if (fd < 0) return -1;
  close(fd);
  char cmd[1024], out[4096];
  snprintf(cmd, sizeof cmd, "%s " RUN_FLAGS " --trace %s", cli_program("mcplan-run"),
           trace_path);
  return cli_run(cmd, out, sizeof out) == 0 ? 0 : -1;
}

static int drop_trace(void **st) {
  (void)st;
  unlink(trace_path);
  return 0;
}

static mcp_world *course_world(void) {
  mcp_world_cfg cfg = {"cassie", "course", 1, NULL};
  char why[256];
  mcp_world *w = mcp_world_create(&cfg, why, sizeof why);
  if (!w) fail_msg("world: %s", why);
  return w;
}

/* Replaying the traced actions reproduces every traced cycle start, and a
 * changed value or a broken file is noticed. */
static void trace_replay(void **st) {
  (void)st;
  mcp_world *w = course_world();
  const mcp_domain *dom = mcp_world_domain(w);
  FILE *f = fopen(trace_path, "r");
  assert_non_null(f);
  frm_row rows[16];
  char why[256];
  int n = frm_trace_read(f, dom, rows, 16, why, sizeof why);
  fclose(f);
  assert_int_equal(n, 5);
  void *s = malloc(dom->state_size);
  assert_non_null(s);
  mcp_world_start(w, s);
  mcp_features acc = {0};
  for (int k = 0; k < n; k++) {
    mcp_obs o;
    frm_cassie_qpos(dom, s, &o);
    assert_int_equal(frm_row_differs(&rows[k], &o), 0);
    frm_row bad = rows[k];
    bad.y += 2e-6;
    assert_int_not_equal(frm_row_differs(&bad, &o), 0);
    assert_int_equal(mcp_world_cycle(w, s, rows[k].action, 0, NULL, &acc, 0, NULL, NULL),
                     MCP_OK);
  }
  /* A replay with another action sequence leaves the trace. */
  mcp_world_start(w, s);
  int differs = 0;
  for (int k = 0; k < n && !differs; k++) {
    mcp_obs o;
    frm_cassie_qpos(dom, s, &o);
    differs = frm_row_differs(&rows[k], &o);
    int other = (rows[k].action + 1) % dom->n_actions;
    assert_int_equal(mcp_world_cycle(w, s, other, 0, NULL, &acc, 0, NULL, NULL), MCP_OK);
  }
  assert_true(differs);
  free(s);

  static const char *const broken[] = {
      "cycle,time\n",
      "cycle,time,action,x,y,z,pitch,vx,status\n0,0.0,hop,0,0,0,0,0,budget\n",
      "cycle,time,action,x,y,z,pitch,vx,status\n1,0.0,walk,0,0,0,0,0,budget\n",
      "cycle,time,action,x,y,z,pitch,vx,status\n0,0.0,walk,0,zero,0,0,0,budget\n"};
  for (size_t i = 0; i < sizeof broken / sizeof broken[0]; i++) {
    FILE *b = tmpfile();
    assert_non_null(b);
    fputs(broken[i], b);
    rewind(b);
    assert_int_equal(frm_trace_read(b, dom, rows, 16, why, sizeof why), -1);
    fclose(b);
  }
  mcp_world_free(w);
}

static int need_display(void) {
  if (gl_ready) return 1;
  if (getenv(OWN_XVFB)) fail_msg("no frames under our own Xvfb: %s", gl_why);
  test_skip_note(
      "no display could be made (%s; xvfb-run not found: apt-get install "
      "xvfb xauth)",
      gl_why);
  return 0;
}

enum { FW = 160,
       FH = 120 };

static double luma(const unsigned char *p) { return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]; }

/* A real frame: not blank, the robot drawn (the frame changes when its
 * bodies are left out), a barrier in view, the same pixels every time, and
 * rendering leaves the simulation as it was. */
static void render_frame(void **st) {
  (void)st;
  if (!need_display()) {
    skip();
    return;
  }
  mcp_world *w = course_world();
  const mcp_domain *dom = mcp_world_domain(w);
  const mjModel *m = ((const cas_ctx *)dom->ctx)->m;
  frm_view v;
  char why[256];
  if (frm_view_init(&v, m, FW, FH, why, sizeof why)) fail_msg("view: %s", why);

  size_t ss = dom->state_size;
  unsigned char *a = malloc(ss), *b = malloc(ss);
  assert_non_null(a);
  assert_non_null(b);
  mcp_world_start(w, a);
  mcp_world_start(w, b);
  mcp_features fa = {0}, fb = {0};
  assert_int_equal(mcp_world_cycle(w, a, 0, 0, NULL, &fa, 0, NULL, NULL), MCP_OK);
  assert_int_equal(mcp_world_cycle(w, b, 0, 0, NULL, &fb, 0, NULL, NULL), MCP_OK);

  mcp_obs o;
  const double *q = frm_cassie_qpos(dom, b, &o);
  double *qpos = malloc(sizeof(double) * (size_t)m->nq);
  assert_non_null(qpos);
  memcpy(qpos, q, sizeof(double) * (size_t)m->nq);
  double path[4] = {0, 0, o.x, o.y};
  frm_look look;
  frm_look_default(&look);
  assert_int_equal(frm_view_render(&v, &look, qpos, path, 2, "t = 0.3 s"), 0);
  size_t npx = (size_t)FW * FH;
  unsigned char *with = malloc(npx * 3);
  assert_non_null(with);
  memcpy(with, v.rgb, npx * 3);

  double sum = 0, sum2 = 0;
  int red = 0;
  for (size_t i = 0; i < npx; i++) {
    const unsigned char *p = with + 3 * i;
    double y = luma(p);
    sum += y;
    sum2 += y * y;
    red += p[0] > p[1] + 60 && p[0] > p[2] + 60;
  }
  double mean = sum / (double)npx, sd = sqrt(sum2 / (double)npx - mean * mean);
  assert_true(sd > 10);
  assert_true(red > (int)(npx / 200));

  assert_int_equal(frm_view_render(&v, &look, qpos, path, 2, "t = 0.3 s"), 0);
  assert_memory_equal(v.rgb, with, npx * 3);
  look.robot = 0;
  assert_int_equal(frm_view_render(&v, &look, qpos, path, 2, "t = 0.3 s"), 0);
  size_t changed = 0;
  for (size_t i = 0; i < npx; i++)
    changed += memcmp(v.rgb + 3 * i, with + 3 * i, 3) != 0;
  assert_true(changed > npx / 100);

  assert_int_equal(mcp_world_cycle(w, a, 0, 0, NULL, &fa, 0, NULL, NULL), MCP_OK);
  assert_int_equal(mcp_world_cycle(w, b, 0, 0, NULL, &fb, 0, NULL, NULL), MCP_OK);
  assert_memory_equal(a, b, ss);

  free(with);
  free(qpos);
  free(a);
  free(b);
  frm_view_free(&v);
  mcp_world_free(w);
}

/* The program: replays the trace and writes a sheet of two small frames;
 * refuses a replay with the wrong course. */
static void program_sheet(void **st) {
  (void)st;
  if (!need_display()) {
    skip();
    return;
  }
  char png_path[] = "/tmp/mcplan-test-frames-png-XXXXXX";
  int fd = mkstemp(png_path);
  assert_true(fd >= 0);
  close(fd);
  char cmd[1024], out[4096];
  snprintf(cmd, sizeof cmd, "%s " RUN_FLAGS " --replay %s --out %s --frames 2 --size 96x72 2>&1",
           cli_program("mcplan-frames"), trace_path, png_path);
  int rc = cli_run(cmd, out, sizeof out);
  if (rc) fail_msg("mcplan-frames exited %d: %s", rc, out);
  assert_non_null(strstr(out, "replayed 5 cycles"));
  FILE *f = fopen(png_path, "rb");
  assert_non_null(f);
  size_t len;
  unsigned char *png = read_all(f, &len);
  fclose(f);
  unlink(png_path);
  int w = 0, h = 0;
  unsigned char *rgb = png_decode(png, len, &w, &h);
  assert_non_null(rgb);
  assert_int_equal(w, 2 * (96 + 6) + 6);
  assert_int_equal(h, 72 + 12);
  free(rgb);
  free(png);

  snprintf(cmd, sizeof cmd,
           "%s --domain cassie --terrain-seed 1 --seed 3 --noise 0.1 "
           "--replay %s --out %s 2>&1",
           cli_program("mcplan-frames"), trace_path, png_path);
  assert_int_equal(cli_run(cmd, out, sizeof out), 1);
  assert_non_null(strstr(out, "replay differs"));
  assert_int_equal(access(png_path, F_OK), -1);
}

/* MuJoCo's own fatal-error handler waits for Enter, which would hang a
 * make or test run. */
static void on_mujoco_error(const char *msg) {
  fprintf(stderr, "test_frames: MuJoCo error: %s\n", msg);
  exit(1);
}

int main(int argc, char **argv) {
  mcp_world_use(mcp_world_kinds_cassie());
  (void)argc;
  /* $DISPLAY if it works, else a private Xvfb: the binary again, under
   * xvfb-run, by its own path whatever directory it was started from. */
  mju_user_error = on_mujoco_error;
  gl_ready = frm_gl_open(gl_why, sizeof gl_why) == 0;
  if (!gl_ready && !getenv(OWN_XVFB)) {
    char self[4096];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    self[n > 0 ? n : 0] = 0;
    setenv(OWN_XVFB, "1", 1);
    char *xargv[] = {"xvfb-run", "-a", "-s", "-screen 0 640x480x24",
                     n > 0 ? self : argv[0], NULL};
    execvp("xvfb-run", xargv);
    unsetenv(OWN_XVFB); /* not installed: carry on without a display */
  }
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(png_roundtrip),
      cmocka_unit_test(trace_replay),
      cmocka_unit_test(render_frame),
      cmocka_unit_test(program_sheet),
  };
  int failed = cmocka_run_group_tests(tests, make_trace, drop_trace);
  frm_gl_close();
  return failed;
}

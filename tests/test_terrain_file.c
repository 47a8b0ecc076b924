/* Terrain files: good files parse to the right lists, every bad line gets
 * its own FILE:LINE message, the writer's output parses back exactly, and
 * the shipped example worlds are valid. */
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

#include "mcplan/domain.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"
#include "mcplan/terrain_file.h"
#include "support/alloc.h"
#include "support/files.h"

static mtf_terrain t;

static void test_good(void **st) {
  (void)st;
  char why[256] = "";
  const char *text =
      "# a comment\n"
      "\n"
      "platform -2 2 0   # trailing comment\n"
      "\tplatform 2 2.5 0.1\r\n"
      "platform 2.65 4 -0.05\n"
      "box 3 0.5 0.25 0.1 0.7 0.5\n"
      "box 1e1 -1.5E-1 -3.1 .2 0.3 0.15";
  assert_int_equal(mtf_parse(text, "good.terrain", &t, why, sizeof why), MCP_OK);
  assert_int_equal(t.n_platforms, 3);
  assert_true(t.platform[0].x0 == -2 && t.platform[0].x1 == 2 && t.platform[0].z == 0);
  assert_true(t.platform[1].x1 == 2.5 && t.platform[1].z == 0.1);
  assert_true(t.platform[2].x0 == 2.65 && t.platform[2].z == -0.05);
  assert_int_equal(t.n_boxes, 2);
  assert_true(t.box[0].x == 3 && t.box[0].y == 0.5 && t.box[0].yaw == 0.25 &&
              t.box[0].hx == 0.1 && t.box[0].hy == 0.7 && t.box[0].hz == 0.5);
  assert_true(t.box[1].x == 10 && t.box[1].y == -0.15 && t.box[1].yaw == -3.1 &&
              t.box[1].hx == 0.2);
  assert_int_equal(mtf_check(&t, why, sizeof why), MCP_OK);
}

/* Each bad line, alone after a good first line, and the exact message. */
static void test_bad_lines(void **st) {
  (void)st;
  static const struct {
    const char *line, *msg;
  } cases[] = {
      {"platform 2 1 0", "f:2: platform: X0 2 must be less than X1 1"},
      {"platform 1 1 0", "f:2: platform: X0 1 must be less than X1 1"},
      {"platform 1.5 3 0",
       "f:2: platform: starts at 1.5, before the previous platform ends (2): "
       "platforms must be in order along x and must not overlap"},
      {"platform -5 -3 0",
       "f:2: platform: starts at -5, before the previous platform ends (2): "
       "platforms must be in order along x and must not overlap"},
      {"platform 3 4 nan", "f:2: Z: 'nan' is not a finite number"},
      {"platform 3 inf 0", "f:2: X1: 'inf' is not a finite number"},
      {"platform 3 4 1e999", "f:2: Z: '1e999' is not a finite number"},
      {"platform 3 4e5 0", "f:2: platform: X1 400000 is out of range (|value| <= 10000)"},
      {"platform 3 4", "f:2: 'platform' needs 3 numbers, got 2 (missing Z)"},
      {"platform", "f:2: 'platform' needs 3 numbers, got 0 (missing X0)"},
      {"platform 3 4 0 5", "f:2: unexpected '5' after the 3 numbers of 'platform'"},
      {"platform 3 4 0 junk", "f:2: unexpected 'junk' after the 3 numbers of 'platform'"},
      {"platform 3 4 0.5m", "f:2: Z: not a number: '0.5m'"},
      {"platform 3,4 5 0", "f:2: X0: not a number: '3,4'"},
      {"platform x 4 0", "f:2: X0: not a number: 'x'"},
      {"box 1 2 0 -0.1 0.2 0.3", "f:2: box: half extent HX must be positive, not -0.1"},
      {"box 1 2 0 0.1 0 0.3", "f:2: box: half extent HY must be positive, not 0"},
      {"box 1 2 0 0.1 0.2 -1", "f:2: box: half extent HZ must be positive, not -1"},
      {"box 1 2 nan 0.1 0.2 0.3", "f:2: YAW: 'nan' is not a finite number"},
      {"box 1 2 0 0.1 0.2", "f:2: 'box' needs 6 numbers, got 5 (missing HZ)"},
      {"box 1 2 0 0.1 0.2 0.3 7", "f:2: unexpected '7' after the 6 numbers of 'box'"},
      {"Platform 3 4 0",
       "f:2: unknown item 'Platform' (platform X0 X1 Z or box X Y YAW HX HY HZ)"},
      {"wall 1 2 3",
       "f:2: unknown item 'wall' (platform X0 X1 Z or box X Y YAW HX HY HZ)"},
      {"pl\xc3\xa4tform 1 2 3",
       "f:2: unknown item 'pl?"
       "?tform' (platform X0 X1 Z or box X Y YAW HX HY HZ)"},
      {"platform 3 4\x07 0", "f:2: a control character in the line"},
      {"\x01\x02 1", "f:2: a control character in the line"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char text[256], why[512] = "";
    snprintf(text, sizeof text, "platform -2 2 0\n%s\n", cases[i].line);
    int rc = mtf_parse(text, "f", &t, why, sizeof why);
    if (rc != MCP_ERR_CONFIG || strcmp(why, cases[i].msg))
      fail_msg("line '%s': rc %d, message '%s', expected '%s'", cases[i].line, rc,
               why, cases[i].msg);
  }
}

static void test_limits(void **st) {
  (void)st;
  char why[256];
  /* empty, or comments only */
  assert_int_equal(mtf_parse("", "e", &t, why, sizeof why), MCP_ERR_CONFIG);
  assert_string_equal(why, "e: no platform or box in the file");
  assert_int_equal(mtf_parse("# nothing\n\n  \n", "e", &t, why, sizeof why), MCP_ERR_CONFIG);
  /* a line too long, on line 3 */
  size_t len = MTF_MAX_LINE + 20;
  char *text = malloc(len + 64);
  strcpy(text, "# x\n# y\n");
  size_t k = strlen(text);
  memset(text + k, ' ', MTF_MAX_LINE + 1);
  text[k + MTF_MAX_LINE + 1] = 0;
  assert_int_equal(mtf_parse(text, "long", &t, why, sizeof why), MCP_ERR_CONFIG);
  assert_string_equal(why, "long:3: line longer than 1024 characters");
  free(text);
  /* too many platforms and boxes */
  size_t cap = 64 * (MTF_MAX_PLATFORMS + MTF_MAX_BOXES + 4);
  char *big = malloc(cap);
  size_t at = 0;
  for (int i = 0; i <= MTF_MAX_PLATFORMS; i++)
    at += (size_t)snprintf(big + at, cap - at, "platform %d %d.5 0\n", i, i);
  assert_int_equal(mtf_parse(big, "many", &t, why, sizeof why), MCP_ERR_CONFIG);
  assert_string_equal(why, "many:513: more than 512 platforms");
  at = 0;
  for (int i = 0; i <= MTF_MAX_BOXES; i++)
    at += (size_t)snprintf(big + at, cap - at, "box %d 0 0 0.1 0.1 0.1\n", i);
  assert_int_equal(mtf_parse(big, "boxes", &t, why, sizeof why), MCP_ERR_CONFIG);
  assert_string_equal(why, "boxes:129: more than 128 boxes");
  /* exactly the maximum is fine */
  at = 0;
  for (int i = 0; i < MTF_MAX_BOXES; i++)
    at += (size_t)snprintf(big + at, cap - at, "box %d 0 0 0.1 0.1 0.1\n", i);
  assert_int_equal(mtf_parse(big, "boxes", &t, why, sizeof why), MCP_OK);
  assert_int_equal(t.n_boxes, MTF_MAX_BOXES);
  free(big);
}

static void test_check(void **st) {
  (void)st;
  char why[256];
  memset(&t, 0, sizeof t);
  t.n_platforms = 2;
  t.platform[0] = (mtf_platform){0, 1, 0};
  t.platform[1] = (mtf_platform){0.5, 2, 0};
  assert_int_equal(mtf_check(&t, why, sizeof why), MCP_ERR_CONFIG);
  assert_string_equal(why,
                      "platform 1: starts at 0.5, before the previous platform ends (1): "
                      "platforms must be in order along x and must not overlap");
  t.platform[1] = (mtf_platform){1, 2, NAN};
  assert_int_equal(mtf_check(&t, why, sizeof why), MCP_ERR_CONFIG);
  assert_string_equal(why, "platform 1: Z is not finite");
  t.platform[1].z = 0;
  assert_int_equal(mtf_check(&t, why, sizeof why), MCP_OK);
  t.n_boxes = 1;
  t.box[0] = (mtf_box){0, 0, 0, 0.1, -0.2, 0.3};
  assert_int_equal(mtf_check(&t, why, sizeof why), MCP_ERR_CONFIG);
  assert_string_equal(why, "box 0: half extent HY must be positive, not -0.2");
  t.n_boxes = MTF_MAX_BOXES + 1;
  assert_int_equal(mtf_check(&t, why, sizeof why), MCP_ERR_CONFIG);
  assert_string_equal(why, "129 boxes (at most 128)");
  t.n_boxes = -1;
  assert_int_equal(mtf_check(&t, why, sizeof why), MCP_ERR_CONFIG);
  t.n_boxes = 0;
  t.n_platforms = MTF_MAX_PLATFORMS + 1;
  assert_int_equal(mtf_check(&t, why, sizeof why), MCP_ERR_CONFIG);
  assert_string_equal(why, "513 platforms (at most 512)");
}

/* The writer's output parses back to exactly the same numbers. */
static void test_write_round_trip(void **st) {
  (void)st;
  static mtf_terrain a, b;
  memset(&a, 0, sizeof a);
  a.n_platforms = 3;
  a.platform[0] = (mtf_platform){-2, 2.0000000000000004, 0.1 + 0.2};
  a.platform[1] = (mtf_platform){2.1234567890123456, 3.3, -1.0 / 3};
  a.platform[2] = (mtf_platform){3.3, 9999.75, 1e-300};
  a.n_boxes = 1;
  a.box[0] = (mtf_box){3.141592653589793, -2.718281828459045, 0.7853981633974483, 0.1, 1.0 / 7, 5e-5};
  char path[] = "/tmp/mtf-test-XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  close(fd);
  char why[256];
  assert_int_equal(mtf_save(path, &a, "written by a test\nsecond line", why, sizeof why),
                   MCP_OK);
  assert_int_equal(mtf_load(path, &b, why, sizeof why), MCP_OK);
  assert_int_equal(b.n_platforms, 3);
  assert_int_equal(b.n_boxes, 1);
  assert_memory_equal(a.platform, b.platform, 3 * sizeof a.platform[0]);
  assert_memory_equal(a.box, b.box, sizeof a.box[0]);
  FILE *f = fopen(path, "r");
  char line[128];
  assert_non_null(fgets(line, sizeof line, f));
  assert_string_equal(line, "# written by a test\n");
  assert_non_null(fgets(line, sizeof line, f));
  assert_string_equal(line, "# second line\n");
  fclose(f);
  /* a NUL byte in a file is named with its line */
  f = fopen(path, "wb");
  fwrite("platform 0 1 0\nplat\0form 1 2 0\n", 1, 32, f);
  fclose(f);
  assert_int_equal(mtf_load(path, &b, why, sizeof why), MCP_ERR_CONFIG);
  char want[300];
  snprintf(want, sizeof want, "%s:2: a NUL byte in the line", path);
  assert_string_equal(why, want);
  unlink(path);
  /* unreadable paths */
  assert_int_equal(mtf_load("/nonexistent/x.terrain", &b, why, sizeof why), MCP_ERR_ARG);
  assert_string_equal(why, "/nonexistent/x.terrain: No such file or directory");
  assert_int_equal(mtf_load("/tmp", &b, why, sizeof why), MCP_ERR_ARG);
  assert_string_equal(why, "/tmp: Is a directory");
  assert_int_equal(mtf_save("/nonexistent/x.terrain", &a, NULL, why, sizeof why), MCP_ERR_ARG);
}

/* The shipped worlds parse, and are what their comments say. */
static void test_examples(void **st) {
  (void)st;
  char why[256];
  assert_int_equal(mtf_load("models/worlds/quarry.terrain", &t, why, sizeof why), MCP_OK);
  assert_true(t.n_platforms > 30);
  assert_int_equal(t.n_boxes, 0);
  assert_true(t.platform[0].x0 <= 0 && t.platform[0].x1 > 0);
  assert_true(t.platform[t.n_platforms - 1].x1 > 45);
  int touching = 0, gaps = 0;
  for (int i = 1; i < t.n_platforms; i++) {
    double g = t.platform[i].x0 - t.platform[i - 1].x1;
    touching += g == 0;
    gaps += g > 0;
    assert_true(g <= 0.2 + 1e-9);
  }
  assert_true(touching >= 4 && gaps >= 20);
  assert_int_equal(mtf_load("models/worlds/yard.terrain", &t, why, sizeof why), MCP_OK);
  assert_int_equal(t.n_platforms, 0);
  assert_true(t.n_boxes >= 10);
}

/* Jitter moves every edge, height and box centre by about sigma and
 * keeps the list valid; sigma 0 changes nothing. */
static void test_jitter(void **st) {
  (void)st;
  static mtf_terrain a, b;
  char why[256];
  assert_int_equal(mtf_load("models/worlds/quarry.terrain", &a, why, sizeof why), MCP_OK);
  mcp_rng r;
  mcp_rng_seed(&r, 9);
  b = a;
  assert_int_equal(mtf_jitter(&b, 0, &r), MCP_OK);
  assert_memory_equal(&a, &b, sizeof a);
  assert_int_equal(mtf_jitter(&b, -1, &r), MCP_ERR_ARG);
  assert_int_equal(mtf_jitter(&b, NAN, &r), MCP_ERR_ARG);
  const double sigma = 0.02;
  double sum2 = 0;
  int n = 0;
  for (int rep = 0; rep < 20; rep++) {
    b = a;
    assert_int_equal(mtf_jitter(&b, sigma, &r), MCP_OK);
    assert_int_equal(mtf_check(&b, why, sizeof why), MCP_OK);
    for (int i = 0; i < a.n_platforms; i++) {
      sum2 += (b.platform[i].z - a.platform[i].z) * (b.platform[i].z - a.platform[i].z);
      n++;
      /* shared edges stay shared */
      if (i > 0 && a.platform[i].x0 == a.platform[i - 1].x1)
        assert_true(b.platform[i].x0 == b.platform[i - 1].x1);
    }
  }
  double rms = sqrt(sum2 / n);
  assert_true(rms > 0.8 * sigma && rms < 1.2 * sigma);
  /* boxes: centres and headings move (sigma / 0.5 m rad), extents do not */
  assert_int_equal(mtf_load("models/worlds/yard.terrain", &a, why, sizeof why), MCP_OK);
  b = a;
  assert_int_equal(mtf_jitter(&b, sigma, &r), MCP_OK);
  assert_true(b.box[0].x != a.box[0].x && b.box[0].y != a.box[0].y);
  assert_true(b.box[0].hx == a.box[0].hx && b.box[0].yaw != a.box[0].yaw);
  double yaw2 = 0;
  int ny = 0;
  for (int rep = 0; rep < 200; rep++) {
    b = a;
    assert_int_equal(mtf_jitter(&b, sigma, &r), MCP_OK);
    for (int i = 0; i < a.n_boxes; i++, ny++)
      yaw2 += (b.box[i].yaw - a.box[i].yaw) * (b.box[i].yaw - a.box[i].yaw);
  }
  double yaw_rms = sqrt(yaw2 / ny);
  assert_true(yaw_rms > 0.8 * sigma / 0.5 && yaw_rms < 1.2 * sigma / 0.5);
  /* platforms draw first: a box list after them leaves their error as it
   * was without boxes */
  assert_int_equal(mtf_load("models/worlds/quarry.terrain", &a, why, sizeof why), MCP_OK);
  mtf_terrain *c = &b;
  *c = a;
  mcp_rng r1, r2;
  mcp_rng_seed(&r1, 5);
  mcp_rng_seed(&r2, 5);
  static mtf_terrain withbox;
  withbox = a;
  withbox.n_boxes = 1;
  withbox.box[0] = (mtf_box){1, 0, 0, 0.2, 0.2, 0.2};
  assert_int_equal(mtf_jitter(c, sigma, &r1), MCP_OK);
  assert_int_equal(mtf_jitter(&withbox, sigma, &r2), MCP_OK);
  assert_memory_equal(c->platform, withbox.platform, sizeof c->platform);
  /* a huge error still gives a valid list */
  assert_int_equal(mtf_load("models/worlds/quarry.terrain", &a, why, sizeof why), MCP_OK);
  assert_int_equal(mtf_jitter(&a, 0.5, &r), MCP_OK);
  assert_int_equal(mtf_check(&a, why, sizeof why), MCP_OK);
}

/* Random and mutated input (run under ASan/UBSan by make SANITIZE=1):
 * the parser accepts or refuses with a FILE:LINE message, never crashes,
 * and whatever it accepts passes the checks. */
static void test_fuzz(void **st) {
  (void)st;
  static char good[1 << 16], text[1 << 16];
  FILE *f = fopen("models/worlds/quarry.terrain", "r");
  assert_non_null(f);
  size_t len = fread(good, 1, sizeof good - 1, f);
  fclose(f);
  good[len] = 0;
  static const char alphabet[] = "platformbox 0123456789.-+eE#\n\tnaif,x";
  mcp_rng r;
  mcp_rng_seed(&r, 11);
  int accepted = 0, refused = 0;
  for (int it = 0; it < 3000; it++) {
    size_t n;
    if (it % 3 == 0) { /* random text from the format's own characters */
      n = mcp_rng_below(&r, 400);
      for (size_t k = 0; k < n; k++)
        text[k] = alphabet[mcp_rng_below(&r, sizeof alphabet - 1)];
    } else { /* the example with a few bytes changed, dropped or repeated */
      memcpy(text, good, len);
      n = len;
      int edits = 1 + (int)mcp_rng_below(&r, 4);
      for (int e = 0; e < edits && n > 1; e++) {
        size_t at = mcp_rng_below(&r, (uint32_t)n);
        switch (mcp_rng_below(&r, 3)) {
          case 0:
            text[at] = it % 7 ? alphabet[mcp_rng_below(&r, sizeof alphabet - 1)]
                              : (char)(1 + mcp_rng_below(&r, 255));
            break;
          case 1:
            memmove(text + at, text + at + 1, n - at - 1);
            n--;
            break;
          default:
            if (n + 8 < sizeof text) {
              memmove(text + at + 8, text + at, n - at);
              n += 8;
            }
        }
      }
    }
    text[n] = 0;
    char why[512] = "";
    int rc = mtf_parse(text, "fuzz", &t, why, sizeof why);
    if (rc == MCP_OK) {
      accepted++;
      assert_int_equal(mtf_check(&t, why, sizeof why), MCP_OK);
    } else {
      refused++;
      assert_int_equal(rc, MCP_ERR_CONFIG);
      assert_true(strncmp(why, "fuzz:", 5) == 0);
    }
  }
  print_message("fuzz: %d accepted, %d refused\n", accepted, refused);
  assert_true(accepted > 100 && refused > 100);
}

/* A file world biped2d cannot use: the refusal names the file and the
 * line of the platform or box at fault, or the file for the whole of it
 * (and counts a single box as one box). */
static void expect_world_refuses(const char *text, const char *says) {
  const char *path = "build/test-terrain-world.terrain";
  assert_int_equal(tfile_write(path, text), 0);
  static mtf_terrain w;
  char why[512] = "";
  assert_int_equal(mtf_load(path, &w, why, sizeof why), MCP_OK);
  mcp_world_cfg wc = {0};
  wc.domain = "biped2d";
  mcp_world *world = mcp_world_create_on(&wc, &w, why, sizeof why);
  if (world) fail_msg("biped2d accepted %s", text);
  print_message("%s\n", why);
  if (!strstr(why, says)) fail_msg("reason '%s', want '%s'", why, says);
}

static void test_world_names_file_and_line(void **st) {
  (void)st;
  const char *f = "build/test-terrain-world.terrain";
  char want[256];
  /* the start in a gap: the platform before it, line 3 */
  snprintf(want, sizeof want,
           "%s:3: biped2d terrain: no platform under the start (x = 0): "
           "it falls in the gap from x = -0.5",
           f);
  expect_world_refuses("# a gap at the start\n\nplatform -5 -0.5 0\nplatform 0.5 9 0\n", want);
  /* the start before the first platform (line 2) */
  snprintf(want, sizeof want,
           "%s:2: biped2d terrain: no platform under the start (x = 0): "
           "the first platform starts at x = 1",
           f);
  expect_world_refuses("# late\nplatform 1 9 0\n", want);
  /* one box (line 3): "1 box", not "1 boxes" */
  snprintf(want, sizeof want, "%s:3: biped2d terrain: 1 box, but biped2d has no obstacles", f);
  expect_world_refuses("platform -5 9 0\n\nbox 3 0 0 0.1 0.5 0.5\n", want);
  snprintf(want, sizeof want, "%s:2: biped2d terrain: 2 boxes, but", f);
  expect_world_refuses("platform -5 9 0\nbox 3 0 0 0.1 0.5 0.5\nbox 5 0 0 0.1 0.5 0.5\n", want);
  /* about the whole file: its name alone */
  static mtf_terrain w;
  assert_int_equal(mtf_load(f, &w, want, sizeof want), MCP_OK);
  char where[300];
  snprintf(want, sizeof want, "%s: ", f);
  assert_string_equal(mtf_where(&w, 0, 0, where, sizeof where), want);
  snprintf(want, sizeof want, "%s:3: ", f);
  assert_string_equal(mtf_where(&w, 'b', 1, where, sizeof where), want);
  /* lists from elsewhere (a message) name no file */
  static mtf_terrain m;
  memset(&m, 0, sizeof m);
  m.n_platforms = 1;
  m.platform[0] = (mtf_platform){0.5, 10, 0};
  char why[256];
  assert_string_equal(mtf_where(&m, 'p', 0, where, sizeof where), "");
  mcp_world_cfg wc = {0};
  wc.domain = "biped2d";
  assert_null(mcp_world_create_on(&wc, &m, why, sizeof why));
  assert_int_equal(strncmp(why, "biped2d terrain: no platform under the start", 44), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_good),
      cmocka_unit_test(test_bad_lines),
      cmocka_unit_test(test_limits),
      cmocka_unit_test(test_check),
      cmocka_unit_test(test_write_round_trip),
      cmocka_unit_test(test_examples),
      cmocka_unit_test(test_jitter),
      cmocka_unit_test(test_fuzz),
      cmocka_unit_test(test_world_names_file_and_line),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

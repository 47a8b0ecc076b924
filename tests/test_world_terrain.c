/* Worlds on terrain data (mcp_world_create_on): built from the lists as
 * they are (their terrain data gives the lists back exactly), refused with
 * a reason when the lists cannot be a world of the domain, and the same
 * run as the generator's world when the lists are a generator's. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/portable.h"
#include "mcplan/runtime.h"
#include "mcplan/terrain_file.h"
#include "mcplan/runtime_cassie.h"

static mtf_terrain a, b;

static void test_lists_back_exactly(void **st) {
  (void)st;
  char why[256];
  const char *files[2] = {"models/worlds/quarry.terrain", "models/worlds/yard.terrain"};
  const char *domains[2] = {"biped2d", "cassie"};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(mtf_load(files[k], &a, why, sizeof why), MCP_OK);
    mcp_world_cfg wc = {.domain = domains[k]};
    mcp_world *w = mcp_world_create_on(&wc, &a, why, sizeof why);
    if (!w) fail_msg("%s: %s", files[k], why);
    assert_string_equal(mcp_world_terrain(w), "file");
    assert_int_equal(mcp_world_terrain_data(w, &b), MCP_OK);
    assert_int_equal(b.n_boxes, a.n_boxes);
    assert_memory_equal(b.box, a.box, sizeof a.box[0] * (size_t)a.n_boxes);
    if (k == 0) {
      assert_int_equal(b.n_platforms, a.n_platforms);
      assert_memory_equal(b.platform, a.platform, sizeof a.platform[0] * (size_t)a.n_platforms);
    } else {
      assert_int_equal(b.n_platforms, 1); /* the floor */
      assert_true(b.platform[0].z == 0);
    }
    mcp_world_free(w);
  }
}

/* A generator's terrain saved as lists walks exactly as the generator's
 * world (biped2d gaps, Cassie's course). */
static void test_same_run_as_generator(void **st) {
  (void)st;
  char why[256];
  const mcp_world_cfg generated[2] = {{.domain = "biped2d", .terrain = "gaps", .terrain_seed = 5},
                                      {.domain = "cassie", .terrain = "course", .terrain_seed = 5}};
  for (int k = 0; k < 2; k++) {
    const mcp_world_cfg *wc = &generated[k];
    mcp_world *g = mcp_world_create(wc, why, sizeof why);
    assert_non_null(g);
    assert_int_equal(mcp_world_terrain_data(g, &a), MCP_OK);
    mcp_world *f = mcp_world_create_on(wc, &a, why, sizeof why);
    if (!f) fail_msg("%s", why);
    const mcp_domain *dg = mcp_world_domain(g), *df = mcp_world_domain(f);
    void *sg = malloc(dg->state_size), *sf = malloc(df->state_size);
    mcp_world_start(g, sg);
    mcp_world_start(f, sf);
    for (int c = 0; c < 12; c++) {
      mcp_features fg = {0}, ff = {0};
      assert_int_equal(mcp_world_cycle(g, sg, dg->default_action, 0, NULL, &fg, 0, NULL, NULL), MCP_OK);
      assert_int_equal(mcp_world_cycle(f, sf, df->default_action, 0, NULL, &ff, 0, NULL, NULL), MCP_OK);
      assert_int_equal(fg.terminal, ff.terminal);
    }
    assert_memory_equal(sg, sf, dg->state_size);
    free(sg);
    free(sf);
    mcp_world_free(g);
    mcp_world_free(f);
  }
}

static void expect_refused(const char *domain, const mtf_terrain *t, const char *msg) {
  char why[256] = "";
  mcp_world_cfg wc = {.domain = domain};
  mcp_world *w = mcp_world_create_on(&wc, t, why, sizeof why);
  if (w) fail_msg("%s accepted (want '%s')", domain, msg);
  if (!strstr(why, msg)) fail_msg("reason '%s', want '%s'", why, msg);
}

static void test_refused(void **st) {
  (void)st;
  memset(&a, 0, sizeof a);
  a.n_platforms = 1;
  a.platform[0] = (mtf_platform){0.5, 10, 0};
  expect_refused("biped2d", &a, "no platform under the start (x = 0)");
  a.platform[0] = (mtf_platform){-2, 10, 0};
  a.n_boxes = 1;
  a.box[0] = (mtf_box){3, 0, 0, 0.1, 0.5, 0.5};
  expect_refused("biped2d", &a, "biped2d has no obstacles");
  a.n_boxes = 0;
  a.n_platforms = 0;
  expect_refused("biped2d", &a, "0 platforms");
  a.n_platforms = 2;
  a.platform[1] = (mtf_platform){5, 12, 0};
  expect_refused("biped2d", &a, "before the previous platform ends");
  a.n_platforms = 1;
  a.platform[0] = (mtf_platform){-5, 200, 0.1};
  expect_refused("cassie", &a, "Cassie walks on a flat floor");
  a.platform[0].z = 0;
  a.n_boxes = 65;
  for (int i = 0; i < 65; i++) a.box[i] = (mtf_box){2.0 + i, 3, 0, 0.1, 0.1, 0.1};
  expect_refused("cassie", &a, "65 boxes, but the model reserves 64 box geoms");
  a.n_boxes = 64;
  char why[256];
  mcp_world_cfg wc = {.domain = "cassie"};
  mcp_world *w = mcp_world_create_on(&wc, &a, why, sizeof why);
  if (!w) fail_msg("64 boxes refused: %s", why);
  mcp_world_free(w);
}

/* The portable state through a world: a full round trip is the state. */
static void test_portable_through_world(void **st) {
  (void)st;
  char why[256];
  const char *domains[2] = {"biped2d", "cassie"};
  for (int k = 0; k < 2; k++) {
    mcp_world_cfg wc = {.domain = domains[k]};
    mcp_world *w = mcp_world_create(&wc, why, sizeof why);
    assert_non_null(w);
    const mcp_domain *d = mcp_world_domain(w);
    void *s = malloc(d->state_size), *t = malloc(d->state_size);
    mcp_world_start(w, s);
    mcp_features f = {0};
    assert_int_equal(mcp_world_cycle(w, s, d->default_action, 0, NULL, &f, 0, NULL, NULL), MCP_OK);
    mcp_portable p, q;
    assert_int_equal(mcp_world_export(w, s, &p), MCP_OK);
    assert_int_equal(mcp_world_import(w, &p, t), MCP_OK);
    assert_int_equal(mcp_world_export(w, t, &q), MCP_OK);
    assert_memory_equal(&p, &q, sizeof p);
    p.nq = 3;
    assert_int_equal(mcp_world_import(w, &p, t), MCP_ERR_STATE);
    free(s);
    free(t);
    mcp_world_free(w);
  }
}

int main(void) {
  mcp_world_use(mcp_world_kinds_cassie());
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lists_back_exactly),
      cmocka_unit_test(test_same_run_as_generator),
      cmocka_unit_test(test_refused),
      cmocka_unit_test(test_portable_through_world),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

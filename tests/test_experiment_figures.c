/* The figures pipeline end to end at toy size: sweeps, summary, gnuplot
 * pictures (PNG and SVG), the Markdown for the README; a rerun resumes and
 * runs nothing again. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>
#include "support/skip.h"

#include "support/files.h"

static char dir[200];

/* A file of the figures' directory, whole. */
static char *slurp(const char *name) {
  char path[300];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return tfile_read(path);
}

/* tools/<script> with the figures' settings `env`, logged into the
 * directory: its exit status. */
static int run_script(const char *env, const char *script) {
  const char *b = getenv("BUILD");
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "FIG_OUT=%s %s FIG_JOBS=2 BUILD=%s bash tools/%s >>%s/log 2>&1", dir,
           env, b && *b ? b : "build", script, dir);
  int st = system(cmd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int figures(void) {
  return run_script("FIG_TRIALS=2 FIG_DURATION=1.5 FIG_HORIZONS=0.6,1.2 FIG_BUDGET=6 "
                    "FIG_BUDGETS=3,6 FIG_HORIZON=0.6 FIG_NOISE=0.05",
                    "figures.sh");
}

static int figure5(void) {
  return run_script("FIG5_TRIALS=2 FIG5_DURATION=0.9 FIG5_HORIZONS=0.6,1.2 FIG5_BUDGET=3",
                    "figure5.sh");
}

/* A fresh directory /tmp/mcp_test_<name>_<pid> for a pipeline (gnuplot
 * needed: the test is skipped, saying why, without it). */
static void fresh_dir(const char *name) {
  if (system("command -v gnuplot >/dev/null 2>&1") != 0)
    TEST_SKIP("gnuplot not found (apt-get install gnuplot-nox)");
  snprintf(dir, sizeof dir, "/tmp/mcp_test_%s_%ld", name, (long)getpid());
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s", dir, dir);
  assert_int_equal(system(cmd), 0);
}

static void test_pipeline(void **st) {
  (void)st;
  fresh_dir("figures");
  char cmd[512];

  assert_int_equal(figures(), 0);
  const char *png[2] = {"fig3.png", "fig4.png"};
  const char *svg[2] = {"fig3.svg", "fig4.svg"};
  for (int k = 0; k < 2; k++) {
    char *p = slurp(png[k]);
    assert_non_null(p);
    assert_memory_equal(p, "\x89PNG", 4);
    free(p);
    p = slurp(svg[k]);
    assert_non_null(p);
    assert_non_null(strstr(p, "<svg"));
    assert_non_null(strstr(p, "</svg>"));
    free(p);
  }
  /* Figure 3: 2 noise levels x (blind + 2 planners x 2 horizons); Figure 4
   * adds 2 planners x 1 new budget (the other is Figure 3's point). */
  char *sum = slurp("summary.csv");
  assert_non_null(sum);
  assert_int_equal(tfile_lines(sum), 1 + 10 + 2);
  free(sum);
  char *md = slurp("figures.md");
  assert_non_null(md);
  assert_non_null(strstr(md, "![Figure 3 analogue](fig3.png)"));
  assert_non_null(strstr(md, "| mcds | gaps | 1.2 | 6 | 0.05 | 2 |"));
  free(md);
  /* Panel files hold one line per horizon / budget. */
  char *d = slurp("fig3_uct_sto.dat");
  assert_int_equal(tfile_lines(d), 2);
  free(d);

  /* A rerun carries on the same results file: nothing is run twice. */
  char *before = slurp("results.csv");
  assert_int_equal(figures(), 0);
  char *after = slurp("results.csv");
  assert_string_equal(before, after);
  free(before);
  free(after);
  char *log = slurp("log");
  assert_non_null(strstr(log, "nothing to run"));
  free(log);
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  assert_int_equal(system(cmd), 0);
}

/* Figure 5 (Cassie) the same way: its own results file, the pictures and
 * the Markdown; a rerun runs nothing again. */
static void test_pipeline_cassie(void **st) {
  (void)st;
  fresh_dir("figure5");
  char cmd[512];

  assert_int_equal(figure5(), 0);
  char *p = slurp("fig5.png");
  assert_non_null(p);
  assert_memory_equal(p, "\x89PNG", 4);
  free(p);
  p = slurp("fig5.svg");
  assert_non_null(p);
  assert_non_null(strstr(p, "</svg>"));
  /* The title names the terrain (the course by default). */
  assert_non_null(strstr(p, "through the barrier course"));
  free(p);
  /* blind + 2 planners x 2 horizons, 2 trials each */
  char *sum = slurp("cassie-summary.csv");
  assert_non_null(sum);
  assert_int_equal(tfile_lines(sum), 1 + 5);
  free(sum);
  char *res = slurp("cassie-results.csv");
  assert_int_equal(tfile_lines(res), 1 + 5 * 2);
  char *d = slurp("fig5_mcds.dat");
  assert_int_equal(tfile_lines(d), 2);
  free(d);
  char *md = slurp("figure5.md");
  assert_non_null(strstr(md, "![Figure 5 analogue](fig5.png)"));
  assert_non_null(strstr(md, "| mcds | course | 1.2 | 3 | 0 | 2 |"));
  free(md);

  assert_int_equal(figure5(), 0);
  char *again = slurp("cassie-results.csv");
  assert_string_equal(res, again);
  free(res);
  free(again);
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  assert_int_equal(system(cmd), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_pipeline),
      cmocka_unit_test(test_pipeline_cassie),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

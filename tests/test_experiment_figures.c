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
  return run_script(
      "FIG_TRIALS=2 FIG_DURATION=1.5 FIG_HORIZONS=0.6,1.2 FIG_BUDGET=6 "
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

/* A picture in both forms: a PNG, and an SVG that holds `says` (may be
 * NULL). */
static void has_picture(const char *png, const char *svg, const char *says) {
  char *p = slurp(png);
  assert_non_null(p);
  assert_memory_equal(p, "\x89PNG", 4);
  free(p);
  p = slurp(svg);
  assert_non_null(p);
  assert_non_null(strstr(p, "<svg"));
  assert_non_null(strstr(p, "</svg>"));
  if (says) assert_non_null(strstr(p, says));
  free(p);
}

/* A file of the directory with `lines` lines (-1: any number), holding
 * each of the NULL-ended strings after it. */
static void has_lines(const char *name, int lines, ...) {
  char *t = slurp(name);
  if (!t) fail_msg("%s/%s: missing", dir, name);
  if (lines >= 0) assert_int_equal(tfile_lines(t), lines);
  va_list ap;
  va_start(ap, lines);
  for (const char *w; (w = va_arg(ap, const char *));)
    if (!strstr(t, w)) fail_msg("%s: no '%s'", name, w);
  va_end(ap);
  free(t);
}

/* A rerun carries on the same results file: nothing is run twice (and
 * the log says so, when `log_says`); then the directory goes. */
static void rerun_changes_nothing(int (*run)(void), const char *results, const char *log_says) {
  char *before = slurp(results);
  assert_non_null(before);
  assert_int_equal(run(), 0);
  char *after = slurp(results);
  assert_string_equal(before, after);
  free(before);
  free(after);
  if (log_says) has_lines("log", -1, log_says, NULL);
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  assert_int_equal(system(cmd), 0);
}

static void test_pipeline(void **st) {
  (void)st;
  fresh_dir("figures");
  assert_int_equal(figures(), 0);
  has_picture("fig3.png", "fig3.svg", NULL);
  has_picture("fig4.png", "fig4.svg", NULL);
  /* Figure 3: 2 noise levels x (blind + 2 planners x 2 horizons); Figure 4
   * adds 2 planners x 1 new budget (the other is Figure 3's point). */
  has_lines("summary.csv", 1 + 10 + 2, NULL);
  has_lines("figures.md", -1, "![Figure 3 analogue](fig3.png)", "| mcds | gaps | 1.2 | 6 | 0.05 | 2 |",
            NULL);
  /* Panel files hold one line per horizon / budget. */
  has_lines("fig3_uct_sto.dat", 2, NULL);
  rerun_changes_nothing(figures, "results.csv", "nothing to run");
}

/* Figure 5 (Cassie) the same way: its own results file, the pictures and
 * the Markdown; a rerun runs nothing again. */
static void test_pipeline_cassie(void **st) {
  (void)st;
  fresh_dir("figure5");
  assert_int_equal(figure5(), 0);
  /* The title names the terrain (the course by default). */
  has_picture("fig5.png", "fig5.svg", "through the barrier course");
  /* blind + 2 planners x 2 horizons, 2 trials each */
  has_lines("cassie-summary.csv", 1 + 5, NULL);
  has_lines("cassie-results.csv", 1 + 5 * 2, NULL);
  has_lines("fig5_mcds.dat", 2, NULL);
  has_lines("figure5.md", -1, "![Figure 5 analogue](fig5.png)", "| mcds | course | 1.2 | 3 | 0 | 2 |",
            NULL);
  rerun_changes_nothing(figure5, "cassie-results.csv", NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_pipeline),
      cmocka_unit_test(test_pipeline_cassie),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

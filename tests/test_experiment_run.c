/* mcplan-experiment end to end, with tiny trials: one run equals workers,
 * equals merged shards (GNU parallel too); resume after an interruption;
 * bad input is refused and results are never overwritten. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <signal.h>
#include <time.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>
#include "support/skip.h"

#include "mcplan/experiment.h"
#include "support/files.h"

/* Short trials of the blind walker and MCDS, with and without noise. */
#define GRID                                                         \
  "--planner blind,mcds --horizon 0.6,1.2 --budget 3 --noise 0,0.1 " \
  "--duration 1.5 --seed 5 --quiet"

static char dir[200];

static const char *bin(void) {
  static char path[300];
  const char *b = getenv("BUILD");
  snprintf(path, sizeof path, "%s/mcplan-experiment", b && *b ? b : "build");
  return path;
}

static const char *file(const char *name) {
  static char buf[16][400];
  static int k;
  char *p = buf[k++ % 16];
  snprintf(p, 400, "%s/%s", dir, name);
  return p;
}

/* Run the program with `args`; stdout and stderr go to a log. Returns the
 * exit status. */
static int run(const char *fmt, ...) {
  char args[2048], cmd[3072];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  snprintf(cmd, sizeof cmd, "%s %s >>%s/log 2>&1", bin(), args, dir);
  int st = system(cmd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The file without its wall-time columns (the last two of each line):
 * everything else must be identical however the work was split. */
static char *deterministic(const char *path) {
  char *s = tfile_read(path);
  if (!s) return NULL;
  char *out = malloc(strlen(s) + 1), *o = out;
  for (char *line = s; *line;) {
    char *nl = strchr(line, '\n');
    size_t len = nl ? (size_t)(nl - line) : strlen(line);
    int commas = 0;
    size_t keep = len;
    for (size_t k = 0; k < len; k++)
      if (line[k] == ',' && ++commas == MCP_EXP_COLUMNS - 2) {
        keep = k;
        break;
      }
    memcpy(o, line, keep);
    o += keep;
    *o++ = '\n';
    line += len + (nl ? 1 : 0);
  }
  *o = '\0';
  free(s);
  return out;
}

/* The file at `path` holds `text`, to the byte. */
static void check_file(const char *path, const char *text) {
  char *now = tfile_read(path);
  assert_non_null(now);
  assert_string_equal(text, now);
  free(now);
}

static int setup(void **st) {
  (void)st;
  snprintf(dir, sizeof dir, "/tmp/mcp_test_exprun_%ld", (long)getpid());
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s", dir, dir);
  return system(cmd);
}

static int teardown(void **st) {
  (void)st;
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  return system(cmd);
}

static void test_jobs_and_shards_equal_one_run(void **st) {
  (void)st;
  assert_int_equal(run(GRID " --trials 3 --out %s", file("one.csv")), 0);
  char *one = deterministic(file("one.csv"));
  assert_non_null(one);
  /* 2 noise levels x (blind + 2 MCDS horizons) x 3 trials, and a header. */
  assert_int_equal(tfile_lines(one), 1 + 2 * 3 * 3);

  assert_int_equal(run(GRID " --trials 3 -j 2 --out %s", file("two.csv")), 0);
  char *two = deterministic(file("two.csv"));
  assert_string_equal(one, two);

  for (int k = 1; k <= 3; k++)
    assert_int_equal(run(GRID " --trials 3 --shard %d/3 --out %s", k,
                         file(k == 1 ? "s1.csv" : k == 2 ? "s2.csv"
                                                         : "s3.csv")),
                     0);
  assert_int_equal(run("--merge %s %s %s %s", file("merged.csv"),
                       file("s3.csv"), file("s1.csv"), file("s2.csv")),
                   0);
  char *merged = deterministic(file("merged.csv"));
  assert_string_equal(one, merged);
  /* Each shard holds a third: together a partition of the trials. */
  char *s1 = tfile_read(file("s1.csv"));
  assert_int_equal(tfile_lines(s1), 1 + 6);
  free(s1);
  free(one);
  free(two);
  free(merged);
}

/* One trial run in process (mcp_exp_trial_once) is the row the program
 * wrote for it: the same seeds, the same walk. */
static void test_trial_in_process_matches_file(void **st) {
  (void)st;
  const char *p = file("row.csv");
  assert_int_equal(run(GRID " --trials 3 --out %s", p), 0);
  mcp_exp_rows rows = {0};
  long partial;
  char why[256];
  assert_int_equal(mcp_exp_load(p, &rows, &partial, why, sizeof why), 0);
  const mcp_exp_row *want = NULL;
  for (size_t k = 0; k < rows.n; k++)
    if (rows.v[k].cfg.planner == MCP_PLANNER_MCDS &&
        rows.v[k].cfg.horizon == 1.2 && rows.v[k].cfg.noise == 0.1 &&
        rows.v[k].trial == 2)
      want = &rows.v[k];
  assert_non_null(want);
  mcp_exp_spec spec;
  mcp_exp_spec_default(&spec);
  spec.seed = 5;
  mcp_exp_row got;
  assert_int_equal(mcp_exp_trial_once(&spec, &want->cfg, 2, &got, why,
                                      sizeof why),
                   0);
  assert_true(got.terrain_seed == want->terrain_seed && got.seed == want->seed);
  assert_int_equal(got.success, want->success);
  assert_int_equal(got.cycles, want->cycles);
  assert_true(got.rms_velocity_error == want->rms_velocity_error);
  assert_true(got.distance == want->distance);
  assert_true(got.rollouts_mean == want->rollouts_mean);
  mcp_exp_rows_free(&rows);
}

static void test_resume_after_interruption(void **st) {
  (void)st;
  const char *full = file("full.csv"), *part = file("part.csv");
  assert_int_equal(run(GRID " --trials 3 --out %s", full), 0);
  char *want = deterministic(full);

  /* More trials later: the first two are not run again. */
  assert_int_equal(run(GRID " --trials 2 --out %s", part), 0);
  assert_int_equal(run(GRID " --trials 3 --resume --out %s", part), 0);
  char *got = deterministic(part);
  assert_string_equal(want, got);
  free(got);

  /* Killed while writing a row: the cut-off row is dropped and rerun. */
  char *text = tfile_read(full);
  size_t n = strlen(text);
  FILE *f = fopen(part, "wb");
  fwrite(text, 1, n - 25, f);
  fclose(f);
  assert_int_equal(run(GRID " --trials 3 --resume --out %s", part), 0);
  got = deterministic(part);
  assert_string_equal(want, got);
  free(got);
  free(text);
  free(want);
}

/* Lines in a file now (0 if it is absent). */
static int lines_now(const char *path) {
  char *s = tfile_read(path);
  int n = s ? tfile_lines(s) : 0;
  free(s);
  return n;
}

/* A real crash: a -j 2 sweep (the program and its workers, one process
 * group) is killed with SIGKILL once some rows are in its file; --resume
 * then finishes it, and the file equals an uninterrupted run's: no row
 * lost, none twice. */
static void test_resume_after_kill_9(void **st) {
  (void)st;
  const char *ref = file("k_ref.csv"), *p = file("k_part.csv");
  const char *grid = GRID " --trials 40 -j 2";
  assert_int_equal(run("%s --out %s", grid, ref), 0);
  char *want = deterministic(ref);
  const int total = 1 + 2 * 3 * 40;
  assert_int_equal(tfile_lines(want), total);

  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    setpgid(0, 0);
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "exec %s %s --out %s >>%s/log 2>&1", bin(), grid,
             p, dir);
    execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
    _exit(127);
  }
  setpgid(pid, pid); /* either side may get here first */
  int at_kill = 0;
  for (int k = 0; k < 20000 && (at_kill = lines_now(p)) < 31; k++) {
    struct timespec ts = {0, 1000000};
    nanosleep(&ts, NULL);
  }
  assert_int_equal(kill(-pid, SIGKILL), 0);
  int wst;
  assert_int_equal(waitpid(pid, &wst, 0), pid);
  assert_true(WIFSIGNALED(wst) && WTERMSIG(wst) == SIGKILL);
  int left = lines_now(p);
  print_message("killed with %d of %d lines written (%d after the kill)\n",
                at_kill, total, left);
  /* Mid-run: some rows written, not all. */
  assert_true(at_kill >= 31);
  assert_true(left < total);

  assert_int_equal(run("%s --resume --out %s", grid, p), 0);
  char *got = deterministic(p);
  assert_string_equal(want, got);
  free(got);
  free(want);
}

static void test_results_never_overwritten(void **st) {
  (void)st;
  const char *p = file("keep.csv");
  assert_int_equal(run(GRID " --trials 1 --out %s", p), 0);
  char *before = tfile_read(p);
  /* Without --resume, an existing results file is an error. */
  assert_int_equal(run(GRID " --trials 2 --out %s", p), 2);
  check_file(p, before);
  /* Another base seed cannot resume this file. */
  assert_int_equal(run(GRID " --trials 2 --resume --seed 6 --out %s", p), 2);
  check_file(p, before);
  /* A file another run is writing (it holds the lock) is refused. */
  int fd = open(p, O_RDWR);
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  assert_int_equal(fcntl(fd, F_SETLK, &fl), 0);
  assert_int_equal(run(GRID " --trials 2 --resume --out %s", p), 2);
  close(fd);
  check_file(p, before);
  char *log = tfile_read(file("log"));
  assert_non_null(strstr(log, "in use by another run"));
  free(log);
  /* A damaged file is refused and left as it is. */
  char *bad = strdup(before);
  char *second = strchr(bad, '\n') + 1;
  memcpy(second, "biped2d,gaps,blimd", 18);
  FILE *f = fopen(p, "wb");
  fputs(bad, f);
  fclose(f);
  assert_int_equal(run(GRID " --trials 2 --resume --out %s", p), 2);
  check_file(p, bad);
  free(bad);
  free(before);
}

static void test_bad_input(void **st) {
  (void)st;
  const char *p = file("never.csv");
  assert_int_equal(run("--planner blind,greedy --out %s", p), 2);
  assert_int_equal(run("--planner '' --out %s", p), 2);
  assert_int_equal(run("--horizon 1.2,,3 --out %s", p), 2);
  assert_int_equal(run("--budget ten --out %s", p), 2);
  assert_int_equal(run("--horizon 0.1 --out %s", p), 2);
  assert_int_equal(run("--trials 0 --out %s", p), 2);
  assert_int_equal(run("--shard 4/3 --out %s", p), 2);
  assert_int_equal(run("--terrain moon --out %s", p), 2);
  assert_int_equal(run("--svg x.svg --out %s", p), 2);
  assert_int_equal(run("--trials 1"), 2);
  /* --foot-fusion: 0 and 1 only, each once, and only where a
   * configuration has the position and map errors it weighs. */
  assert_int_equal(run("--planner mcds --foot-fusion 2 --out %s", p), 2);
  assert_int_equal(run("--planner mcds --foot-fusion 1,1 --out %s", p), 2);
  assert_int_equal(run("--planner mcds --foot-fusion 0,1,0 --out %s", p), 2);
  assert_int_equal(run("--planner mcds --state-error-pos 0.01 --foot-fusion 0,1 --out %s", p), 2);
  /* None of these created a results file. */
  assert_int_equal(access(p, F_OK), -1);
  char *log = tfile_read(file("log"));
  assert_non_null(strstr(log, "unknown planner 'greedy'"));
  assert_non_null(strstr(log, "empty"));
  assert_non_null(strstr(log, "--foot-fusion: '2' is not 0 or 1"));
  assert_non_null(strstr(log, "--foot-fusion: '1' given twice"));
  assert_non_null(strstr(log, "--foot-fusion: 0, 1 or 0,1, not 0,1,0"));
  assert_non_null(strstr(log, "--foot-fusion needs a position error and a map error"));
  free(log);
}

/* The documented cluster recipe, run locally: GNU parallel runs the shards,
 * the merge equals one run. */
static void test_gnu_parallel_shards(void **st) {
  (void)st;
  if (system("command -v parallel >/dev/null 2>&1") != 0)
    TEST_SKIP("GNU parallel not found (apt-get install parallel)");
  char cmd[1024];
  const char *b = getenv("BUILD");
  snprintf(cmd, sizeof cmd,
           "BUILD=%s bash tools/shards-parallel-test.sh %s/par >>%s/log 2>&1",
           b && *b ? b : "build", dir, dir);
  int rc = system(cmd);
  assert_true(WIFEXITED(rc) && WEXITSTATUS(rc) == 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_jobs_and_shards_equal_one_run),
      cmocka_unit_test(test_trial_in_process_matches_file),
      cmocka_unit_test(test_resume_after_interruption),
      cmocka_unit_test(test_resume_after_kill_9),
      cmocka_unit_test(test_results_never_overwritten),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_gnu_parallel_shards),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}

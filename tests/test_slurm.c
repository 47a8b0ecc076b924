/* Sweeps on a real Slurm cluster: runs tools/slurm-check.sh once (a
 * single-node cluster in a scratch directory, root only) and checks each of
 * its stages by the line it prints, then that none of its daemons or job
 * steps outlived it. Where Slurm cannot run (not root, packages missing,
 * ports taken) the script fails and so does every case here: no skip. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>

static char logpath[128];
static char *out;  /* everything the script printed */
static int status; /* its exit status, or -1 */

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)(n > 0 ? n : 0) + 1);
  if (!s) {
    fclose(f);
    return NULL;
  }
  if (n < 0 || fread(s, 1, (size_t)n, f) != (size_t)n) n = 0;
  s[n] = '\0';
  fclose(f);
  return s;
}

/* The sanitizer build's programs are several times slower: the same check
 * with 3 trials a point instead of 8 keeps it near a minute. */
#if defined(__SANITIZE_ADDRESS__)
#define TRIALS 3
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TRIALS 3
#endif
#endif
#ifndef TRIALS
#define TRIALS 8
#endif

static int run_check(void **st) {
  (void)st;
  const char *b = getenv("BUILD");
  snprintf(logpath, sizeof logpath, "/tmp/mcp_test_slurm_%ld.log", (long)getpid());
  char cmd[512];
  snprintf(cmd, sizeof cmd,
           "BUILD=%s MCPLAN_SLURM_TRIALS=%d bash tools/slurm-check.sh >%s 2>&1",
           b && *b ? b : "build", TRIALS, logpath);
  int r = system(cmd);
  status = WIFEXITED(r) ? WEXITSTATUS(r) : -1;
  out = slurp(logpath);
  if (!out) out = calloc(1, 1);
  /* The whole log once, so a failure shows why. */
  if (status != 0) fprintf(stdout, "slurm-check exited %d:\n%s\n", status, out);
  return out ? 0 : -1;
}

static int done(void **st) {
  (void)st;
  free(out);
  unlink(logpath);
  return 0;
}

static void expect(const char *line) {
  if (!strstr(out, line)) fail_msg("slurm-check did not print \"%s\" (exit %d)", line, status);
}

static void test_cluster_up(void **st) {
  (void)st;
  expect("slurm-check: cluster up in ");
}

static void test_array_merged_equals_local_run(void **st) {
  (void)st;
  expect("ok: 1: 4 shards + merge: ");
  expect("ok: 1: resubmitting a finished sweep submits nothing");
}

static void test_cancelled_shard_resubmitted(void **st) {
  (void)st;
  expect("ok: 2: task ");
  expect("ok: 2: after the resubmission: ");
  expect("ok: 2: resubmitted shard 2 only; ");
}

static void test_figures_via_slurm(void **st) {
  (void)st;
  expect("ok: 3: Figures 3 and 4 via Slurm: ");
  expect("ok: 3: Figure 5 via Slurm: ");
  expect("ok: 3: make figures SLURM=1 at toy size");
}

/* No process may still name the scratch directory on its command line
 * (munged, slurmctld, slurmd all do) once the script has ended. */
static void test_no_daemon_outlives_the_check(void **st) {
  (void)st;
  assert_int_equal(status, 0);
  const char *p = strstr(out, "cluster up in ");
  assert_non_null(p);
  p += strlen("cluster up in ");
  char scratch[256];
  size_t n = strcspn(p, ":");
  assert_true(n > 0 && n < sizeof scratch);
  memcpy(scratch, p, n);
  scratch[n] = '\0';
  DIR *d = opendir("/proc");
  assert_non_null(d);
  struct dirent *e;
  int left = 0;
  while ((e = readdir(d))) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    char path[300], buf[4096];
    snprintf(path, sizeof path, "/proc/%s/cmdline", e->d_name);
    FILE *f = fopen(path, "rb");
    if (!f) continue;
    size_t k = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    for (size_t i = 0; i < k; i++)
      if (buf[i] == '\0') buf[i] = ' ';
    buf[k] = '\0';
    if (strstr(buf, scratch)) {
      fprintf(stdout, "still running: pid %s: %s\n", e->d_name, buf);
      left++;
    }
  }
  closedir(d);
  assert_int_equal(left, 0);
  assert_non_null(strstr(out, "all passed"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_cluster_up),
      cmocka_unit_test(test_array_merged_equals_local_run),
      cmocka_unit_test(test_cancelled_shard_resubmitted),
      cmocka_unit_test(test_figures_via_slurm),
      cmocka_unit_test(test_no_daemon_outlives_the_check),
  };
  return cmocka_run_group_tests(tests, run_check, done);
}

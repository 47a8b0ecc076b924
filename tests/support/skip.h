/* Skipping a test, loudly. A test that cannot run here (a tool or a
 * network namespace is missing) says why on a line starting "SKIP:" and
 * then skips; tools/run-tests.sh counts the skip, prints the reason in its
 * summary, and fails the run under CI=true. Never skip without this. */
#ifndef MCPLAN_TEST_SKIP_H
#define MCPLAN_TEST_SKIP_H

/* Prints "SKIP: <reason>" (printf format) on stdout. */
void test_skip_note(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Say why, then cmocka's skip() (which leaves the test case). */
#define TEST_SKIP(...)           \
  do {                           \
    test_skip_note(__VA_ARGS__); \
    skip();                      \
  } while (0)

#endif

/* The reason line of a skip ("SKIP: ..."), which tools/run-tests.sh
 * collects, prints and, under CI, fails: no test skips silently. */
#include "skip.h"

#include <stdarg.h>
#include <stdio.h>

void test_skip_note(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputs("SKIP: ", stdout);
  vprintf(fmt, ap);
  fputc('\n', stdout);
  va_end(ap);
  fflush(stdout);
}

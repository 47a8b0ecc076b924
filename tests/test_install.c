/* make install gives a robot's software what it needs: headers, library,
 * programs and a pkg-config file that links (tools/test-install.sh). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "support/cli.h"

static void test_install_and_link(void **st) {
  (void)st;
  static char out[8192];
  int rc = cli_run("bash tools/test-install.sh 2>&1", out, sizeof out);
  if (rc != 0) fail_msg("tools/test-install.sh failed (%d):\n%s", rc, out);
  assert_non_null(strstr(out, "install ok"));
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_install_and_link)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}

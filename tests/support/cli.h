/* Running the project's programs from tests: the build directory comes
 * from $BUILD (set by tools/run-tests.sh), default "build". */
#ifndef MCPLAN_TEST_CLI_H
#define MCPLAN_TEST_CLI_H

#include <stddef.h>

/* Path of program `name` ("mcplan-run") in the build directory. */
const char *cli_program(const char *name);

/* Run `cmd` with /bin/sh, capturing stdout into `out` (NUL-terminated,
 * truncated to cap-1). Returns the exit status, or -1 if it did not exit. */
int cli_run(const char *cmd, char *out, size_t cap);

/* Run program `name` with `args`, stderr joined to stdout: the test fails
 * unless it exits with `status` (CLI_FAILS: any status but 0) and each
 * of the NULL-ended strings after `status` is in its output. */
enum { CLI_FAILS = -2 };
void cli_expect(const char *name, const char *args, int status, ...);

/* Copy `json` into `out` without the members whose key contains "wall"
 * (wall-clock figures differ between identical runs). */
void cli_strip_wall(const char *json, char *out, size_t cap);

#endif

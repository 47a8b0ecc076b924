/* Flags both LCM programs take: the LCM URL, the channel names and the
 * injected faults. The declarations are public (mcplan/lcm.h: mlcm_cli,
 * mlcm_cli_parse, mlcm_cli_open, ...); this header is kept for the
 * library's own files. */
#ifndef MCPLAN_LCM_CLI_H
#define MCPLAN_LCM_CLI_H

#include <stdarg.h>

#include "mcplan/lcm.h"

/* A node's line, printf-formatted (at most 511 bytes), to `log` (NULL:
 * nowhere): the nodes' say(). */
void mlcm_log_vsay(mlcm_log_fn log, void *user, int cycle_line, const char *fmt, va_list ap)
    __attribute__((format(printf, 4, 0)));

#endif

/* Flags both LCM programs take: the LCM URL, the channel names and the
 * injected faults. The declarations are public (mcplan/lcm.h: mlcm_cli,
 * mlcm_cli_parse, mlcm_cli_open, ...); this header is kept for the
 * library's own files. */
#ifndef MCPLAN_LCM_CLI_H
#define MCPLAN_LCM_CLI_H

#include "mcplan/lcm.h"

#endif

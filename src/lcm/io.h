/* Waiting for LCM traffic without blocking past a deadline. */
#ifndef MCPLAN_LCM_IO_H
#define MCPLAN_LCM_IO_H

#include <lcm/lcm.h>

/* Wait up to `timeout` s (0: just look) for a message, then handle every
 * message already queued. Returns MCP_OK (a signal or the timeout ends the
 * wait too) or MCP_ERR_IO on an LCM error. */
int mlcm_io_pump(lcm_t *lcm, double timeout);

#endif

#include "lcm/io.h"

#include <errno.h>
#include <math.h>
#include <poll.h>

#include "mcplan/domain.h"

int mlcm_io_pump(lcm_t *lcm, double timeout) {
  struct pollfd p = {lcm_get_fileno(lcm), POLLIN, 0};
  int ms = timeout <= 0 ? 0 : (int)ceil(timeout * 1e3);
  int rc = poll(&p, 1, ms);
  if (rc < 0) return errno == EINTR ? MCP_OK : MCP_ERR_IO;
  while (rc > 0) rc = lcm_handle_timeout(lcm, 0);
  return rc < 0 ? MCP_ERR_IO : MCP_OK;
}

/* One run per results file: a second run appending to it at the same time
 * would interleave rows with its own sort. An fcntl write lock on the file
 * itself, held for the whole run (it goes with the process, even on kill
 * -9). */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "mcplan/experiment.h"

int mcp_exp_lock_take(const char *path, int *fd, char *why, size_t wn) {
  *fd = -1;
  int lk = open(path, O_RDWR | O_CREAT, 0666);
  if (lk < 0) {
    snprintf(why, wn, "cannot open %s: %s", path, strerror(errno));
    return MCP_ERR_ARG;
  }
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (fcntl(lk, F_SETLK, &fl) < 0) {
    snprintf(why, wn, "%s is in use by another run", path);
    close(lk);
    return MCP_ERR_ARG;
  }
  *fd = lk;
  return MCP_OK;
}

void mcp_exp_lock_release(int fd) {
  if (fd >= 0) close(fd);
}

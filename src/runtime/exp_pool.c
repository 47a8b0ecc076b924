/* A pool of worker processes: each takes the next unit from a counter in
 * shared memory, turns it into one line and writes it whole to a pipe; the
 * parent hands every line to the sink as it arrives. A worker's failure
 * travels back the same way ("!CODE reason"), so nothing here prints. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS for the workers' shared counter */
#include <errno.h>
#include <limits.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "mcplan/experiment.h"

/* The next unit to take and an abort flag, in memory mapped before fork. */
typedef struct shared {
  atomic_long next;
  atomic_int abort;
} shared;

/* The pool's first failure: its code and reason. */
static void fail_once(int *rc, char *why, size_t wn, int code,
                      const char *text) {
  if (*rc) return;
  *rc = code;
  snprintf(why, wn, "%s", text);
}

static int run_inline(long n, const mcp_exp_pool_ops *ops, char *why,
                      size_t wn) {
  int rc = MCP_OK;
  for (long q = 0; q < n && !rc; q++) {
    char line[MCP_EXP_LINE];
    rc = ops->work(ops->user, q, line, sizeof line, why, wn);
    if (!rc) rc = ops->sink(ops->user, line, why, wn);
  }
  if (ops->fini) ops->fini(ops->user);
  return rc;
}

/* A worker: units until none is left or another failed; exits. */
static void worker(shared *sh, int fd, long n, const mcp_exp_pool_ops *ops) {
  int code = 0;
  for (;;) {
    long q = atomic_fetch_add(&sh->next, 1);
    if (q >= n || atomic_load(&sh->abort)) break;
    char line[MCP_EXP_LINE], why[256];
    int rc = ops->work(ops->user, q, line, sizeof line, why, sizeof why);
    if (rc) {
      snprintf(line, sizeof line, "!%d %s\n", rc, why);
      atomic_store(&sh->abort, 1);
      code = 1;
    }
    /* One write of less than PIPE_BUF bytes: lines never interleave. */
    size_t len = strlen(line);
    if (write(fd, line, len) != (ssize_t)len) {
      atomic_store(&sh->abort, 1);
      code = 1;
    }
    if (code) break;
  }
  if (ops->fini) ops->fini(ops->user);
  _exit(code);
}

int mcp_exp_pool_run(int jobs, long n, const mcp_exp_pool_ops *ops, char *why,
                     size_t wn) {
  if (n <= 0) return MCP_OK;
  if (!ops || !ops->work || !ops->sink || jobs < 1 || jobs > MCP_EXP_MAX_JOBS) {
    snprintf(why, wn, "bad worker pool arguments");
    return MCP_ERR_ARG;
  }
  if (jobs > n) jobs = (int)n;
  if (jobs == 1) return run_inline(n, ops, why, wn);
  shared *sh = mmap(NULL, sizeof *sh, PROT_READ | PROT_WRITE,
                    MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (sh == MAP_FAILED) {
    snprintf(why, wn, "mmap: %s", strerror(errno));
    return MCP_ERR_IO;
  }
  atomic_init(&sh->next, 0);
  atomic_init(&sh->abort, 0);
  int fds[2];
  if (pipe(fds)) {
    snprintf(why, wn, "pipe: %s", strerror(errno));
    munmap(sh, sizeof *sh);
    return MCP_ERR_IO;
  }
  fflush(NULL);
  pid_t pids[MCP_EXP_MAX_JOBS];
  int started = 0, rc = MCP_OK;
  char msg[512];
  for (int w = 0; w < jobs; w++) {
    pid_t pid = fork();
    if (pid < 0) {
      snprintf(msg, sizeof msg, "fork: %s", strerror(errno));
      fail_once(&rc, why, wn, MCP_ERR_IO, msg);
      atomic_store(&sh->abort, 1);
      break;
    }
    if (pid == 0) {
      close(fds[0]);
      worker(sh, fds[1], n, ops);
    }
    pids[started++] = pid;
  }
  close(fds[1]);
  /* Lines arrive whole; split the stream at newlines. */
  char buf[8192];
  size_t have = 0;
  for (;;) {
    ssize_t got = read(fds[0], buf + have, sizeof buf - 1 - have);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    have += (size_t)got;
    buf[have] = '\0';
    char *p = buf, *nl;
    while ((nl = strchr(p, '\n'))) {
      char save = nl[1];
      nl[1] = '\0';
      if (p[0] == '!') {
        /* A worker's failure: "!CODE reason". */
        char *end;
        long code = strtol(p + 1, &end, 10);
        *nl = '\0';
        fail_once(&rc, why, wn, code < 0 && code > INT_MIN ? (int)code : MCP_ERR_IO,
                  *end == ' ' ? end + 1 : end);
        *nl = '\n';
      } else if (!rc) {
        int s = ops->sink(ops->user, p, msg, sizeof msg);
        if (s) {
          fail_once(&rc, why, wn, s, msg);
          atomic_store(&sh->abort, 1);
        }
      }
      nl[1] = save;
      p = nl + 1;
    }
    have = (size_t)(buf + have - p);
    memmove(buf, p, have);
  }
  close(fds[0]);
  for (int w = 0; w < started; w++) {
    int st;
    while (waitpid(pids[w], &st, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
      fail_once(&rc, why, wn, MCP_ERR_IO, "a worker process failed");
  }
  munmap(sh, sizeof *sh);
  return rc;
}

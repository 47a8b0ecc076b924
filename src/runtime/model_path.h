/* Where a program finds a data file of the installed tree (a MuJoCo model)
 * wherever it was installed: nothing about the prefix is compiled in, so
 * `make; make install PREFIX=/opt/mc` gives programs that work from
 * /opt/mc/bin, and the same binaries work from the source tree. */
#ifndef MCPLAN_RUNTIME_MODEL_PATH_H
#define MCPLAN_RUNTIME_MODEL_PATH_H

#include <stddef.h>

/* The environment variable naming a directory of models; it overrides the
 * default places (but not an explicit path). */
#define MCP_MODEL_DIR_ENV "MCPLAN_MODEL_DIR"

/* Path of model `file` (e.g. "cassie.xml") into buf[n]. `given` (the
 * --model flag, may be NULL) is used alone when set; else
 * $MCPLAN_MODEL_DIR/file alone when that is set; else the first readable
 * of ./models/file (the source tree) and <dir of the running
 * program>/../share/mcplan/models/file (the installed tree). Returns 0, or
 * MCP_ERR_ARG with `why` naming every path tried and how to override. */
int mcp_model_path(const char *given, const char *file, char *buf, size_t n,
                   char *why, size_t why_len);

#endif

/* Before anything runs: nothing is written to a results file unless it is
 * absent, empty, or a valid file of this experiment being resumed. */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "mcplan/experiment.h"

int mcp_exp_resume_check(const mcp_exp_spec *s, mcp_exp_rows *done,
                         int *fresh, mcp_exp_note_fn note, void *user,
                         char *why, size_t wn) {
  struct stat st;
  *fresh = 1;
  if (stat(s->out, &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      snprintf(why, wn, "%s is not a regular file", s->out);
      return MCP_ERR_ARG;
    }
    if (st.st_size > 0 && !s->resume) {
      snprintf(why, wn,
               "%s already holds results: pass --resume to carry on, or "
               "choose another --out (results are never overwritten)",
               s->out);
      return MCP_ERR_ARG;
    }
    *fresh = st.st_size == 0;
  }
  if (*fresh) return MCP_OK;
  long partial;
  char err[512];
  if (mcp_exp_load(s->out, done, &partial, err, sizeof err)) {
    snprintf(why, wn, "%s (file left as it is)", err);
    return MCP_ERR_ARG;
  }
  long dup;
  if (mcp_exp_rows_sort(done, &dup)) {
    snprintf(why, wn,
             "%s: trial %ld of one configuration appears twice (file left "
             "as it is)",
             s->out, done->v[dup].trial);
    return MCP_ERR_ARG;
  }
  for (size_t k = 0; k < done->n; k++) {
    uint64_t ts, sd;
    mcp_exp_trial_seeds(s->seed, done->v[k].trial, &ts, &sd);
    if (ts != done->v[k].terrain_seed || sd != done->v[k].seed) {
      snprintf(why, wn,
               "%s: trial %ld was run with another --seed (terrain seed "
               "%llu, expected %llu); file left as it is",
               s->out, done->v[k].trial,
               (unsigned long long)done->v[k].terrain_seed,
               (unsigned long long)ts);
      return MCP_ERR_ARG;
    }
  }
  if (partial >= 0) {
    /* An interrupted write: the cut-off row is run again. */
    if (truncate(s->out, (off_t)partial)) {
      snprintf(why, wn, "%s: cannot cut off the partial last line: %s",
               s->out, strerror(errno));
      return MCP_ERR_ARG;
    }
    if (note) {
      snprintf(err, sizeof err,
               "%s: dropped a cut-off last line (that trial runs again)",
               s->out);
      note(user, err);
    }
    *fresh = partial == 0;
  }
  if (!*fresh && mcp_exp_file_old(s->out)) {
    /* Rows of an older version (no dgen, reuse, noise_samples or fall_tau,
     * or none of a later version's columns) read with their defaults; the file is rewritten in this version
     * before rows of it are appended (atomically, as a finished run sorts
     * it). */
    if (mcp_exp_write_atomic(s->out, done, err, sizeof err)) {
      snprintf(why, wn, "%s (file left as it is)", err);
      return MCP_ERR_ARG;
    }
    if (note) {
      snprintf(err, sizeof err,
               "%s: rewritten as a version %d results file (the columns it "
               "lacked at their defaults: the settings its rows ran with)",
               s->out, MCP_EXP_VERSION);
      note(user, err);
    }
  }
  return MCP_OK;
}

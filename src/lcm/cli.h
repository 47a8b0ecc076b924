/* Flags both LCM programs take: the LCM URL and the channel names. */
#ifndef MCPLAN_LCM_CLI_H
#define MCPLAN_LCM_CLI_H

#include <stddef.h>

typedef struct mlcm_cli {
  const char *url; /* NULL: LCM's default (LCM_DEFAULT_URL or udpm) */
  const char *ch_state, *ch_action, *ch_status, *ch_terrain;
  const char *ch_plan; /* the planner's intention, for people (lcm/plan.h) */
} mlcm_cli;

void mlcm_cli_default(mlcm_cli *c);
/* As mcp_opts_parse_one: 1 consumed, 0 not ours, -1 bad (message in err). */
int mlcm_cli_parse_one(mlcm_cli *c, int argc, char **argv, int *i, char *err,
                       size_t err_len);
const char *mlcm_cli_usage(void);

/* A program's own flags, tried after the shared ones; as
 * mlcm_cli_parse_one: 1 consumed, 0 not ours, -1 bad (message in err). */
typedef int (*mlcm_cli_flag_fn)(void *user, int argc, char **argv, int *i,
                                char *err, size_t err_len);

struct mcp_opts;
/* The flag loop of both LCM programs: the world/planner flags
 * (mcp_opts_parse_one), then the LCM ones, then `own` (may be NULL).
 * Returns 0, or MCP_ERR_ARG with the bad flag named in `err`. */
int mlcm_cli_parse(struct mcp_opts *opts, mlcm_cli *c, mlcm_cli_flag_fn own,
                   void *user, int argc, char **argv, char *err,
                   size_t err_len);

struct _lcm_t;
/* Open LCM at c->url; on failure NULL, with the reason and the usual cure
 * (a multicast route) in `why`. */
struct _lcm_t *mlcm_cli_open(const mlcm_cli *c, char *why, size_t why_len);

#endif

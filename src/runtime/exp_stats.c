/* Summaries of results: success rates with Wilson intervals, velocity
 * errors with Student t intervals. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/experiment.h"

void mcp_exp_wilson(long k, long n, double z, double *lo, double *hi) {
  if (n <= 0 || k < 0 || k > n) {
    *lo = *hi = NAN;
    return;
  }
  double p = (double)k / (double)n, nn = (double)n, z2 = z * z;
  double denom = 1.0 + z2 / nn;
  double centre = (p + z2 / (2 * nn)) / denom;
  double half = z / denom * sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  *lo = centre - half;
  *hi = centre + half;
  /* Exact at the ends: rounding must not put 0/n above 0 or n/n below 1. */
  if (k == 0) *lo = 0;
  if (k == n) *hi = 1;
}

double mcp_exp_t975(long df) {
  /* Tabulated below 31 degrees of freedom, where the expansion is poor. */
  static const double table[31] = {
      NAN, 12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
      2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
      2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069,
      2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (df < 1) return NAN;
  if (df <= 30) return table[df];
  /* Cornish-Fisher expansion of t about the normal quantile. */
  const double z = 1.959963984540054, v = (double)df;
  double z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2, z9 = z7 * z2;
  return z + (z3 + z) / (4 * v) + (5 * z5 + 16 * z3 + 3 * z) / (96 * v * v) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * v * v * v) +
         (79 * z9 + 776 * z7 + 1482 * z5 - 1920 * z3 - 945 * z) /
             (92160 * v * v * v * v);
}

long mcp_exp_summarize(const mcp_exp_rows *rows, mcp_exp_summary **out) {
  *out = NULL;
  if (!rows->n) return 0;
  mcp_exp_summary *s = calloc(rows->n, sizeof *s);
  if (!s) return MCP_ERR_SIZE;
  long m = 0;
  for (size_t a = 0; a < rows->n;) {
    size_t b = a;
    while (b < rows->n && mcp_exp_config_eq(&rows->v[a].cfg, &rows->v[b].cfg))
      b++;
    mcp_exp_summary *q = &s[m++];
    q->cfg = rows->v[a].cfg;
    double vs = 0, sim = 0, wall = 0;
    for (size_t k = a; k < b; k++) {
      const mcp_exp_row *r = &rows->v[k];
      q->n++;
      sim += r->sim_mean;
      wall += r->wall_ms_mean;
      if (r->cause >= 0 && r->cause < MCP_EXP_CAUSE__COUNT) q->causes[r->cause]++;
      if (r->success) {
        q->successes++;
        q->n_vel++;
        vs += r->rms_velocity_error;
      }
    }
    q->rate = (double)q->successes / (double)q->n;
    mcp_exp_wilson(q->successes, q->n, 1.959963984540054, &q->rate_lo,
                   &q->rate_hi);
    q->sim_mean = sim / (double)q->n;
    q->wall_ms_mean = wall / (double)q->n;
    q->vel_mean = q->vel_lo = q->vel_hi = NAN;
    if (q->n_vel > 0) q->vel_mean = vs / (double)q->n_vel;
    if (q->n_vel > 1) {
      double ss = 0;
      for (size_t k = a; k < b; k++)
        if (rows->v[k].success) {
          double d = rows->v[k].rms_velocity_error - q->vel_mean;
          ss += d * d;
        }
      double sd = sqrt(ss / (double)(q->n_vel - 1));
      double half = mcp_exp_t975(q->n_vel - 1) * sd / sqrt((double)q->n_vel);
      /* The mean of non-negative errors is non-negative. */
      q->vel_lo = fmax(0.0, q->vel_mean - half);
      q->vel_hi = q->vel_mean + half;
    }
    a = b;
  }
  *out = s;
  return m;
}

/* The configuration's label (planner, generator, reuse), K when the
 * plans were scored under noise samples and tau with a fall discount. */
static const char *label(char *buf, size_t n, const mcp_exp_summary *q) {
  char lab[48], k[16] = "", t[24] = "", e[160];
  const char *base = mcp_exp_config_label(&q->cfg, lab, sizeof lab);
  if (q->cfg.noise_samples > 0) snprintf(k, sizeof k, " K=%d", q->cfg.noise_samples);
  if (q->cfg.fall_tau > 0) snprintf(t, sizeof t, " tau=%g", q->cfg.fall_tau);
  mcp_exp_config_errors(&q->cfg, e, sizeof e);
  snprintf(buf, n, "%s%s%s%s", base, k, t, e);
  return buf;
}

/* Horizon, budget and cp mean nothing to the blind walker. */
static void param(char *buf, size_t n, const mcp_exp_summary *q, double v) {
  if (q->cfg.planner == MCP_PLANNER_BLIND) snprintf(buf, n, "-");
  else snprintf(buf, n, "%g", v);
}

/* A point's velocity error: the mean and its interval, or why there is
 * none; `md`: in the Markdown table's words. */
static void vel_text(char *buf, size_t n, const mcp_exp_summary *q, int md) {
  if (q->n_vel > 1)
    snprintf(buf, n, md ? "%.3f (%.3f-%.3f)" : "%.3f [%.3f, %.3f]", q->vel_mean, q->vel_lo,
             q->vel_hi);
  else if (q->n_vel == 1)
    snprintf(buf, n, md ? "%.3f (1 trial)" : "%.3f (one trial)", q->vel_mean);
  else
    snprintf(buf, n, "%s", md ? "-" : "- (no successes)");
}

void mcp_exp_summary_print(FILE *f, const mcp_exp_summary *s, long n) {
  fprintf(f, "%-8s %-6s %-11s %7s %7s %6s %5s %5s  %-22s  %-26s %9s\n",
          "domain", "terr.", "planner", "horizon", "budget", "noise", "cp",
          "n", "success [95% CI]", "vel. err m/s [95% CI]", "sim s/cyc");
  for (long k = 0; k < n; k++) {
    const mcp_exp_summary *q = &s[k];
    char h[16], b[16], cp[16], vel[48], name[224];
    param(h, sizeof h, q, q->cfg.horizon);
    param(b, sizeof b, q, q->cfg.budget);
    param(cp, sizeof cp, q, q->cfg.cp);
    vel_text(vel, sizeof vel, q, 0);
    char rate[48];
    snprintf(rate, sizeof rate, "%5.1f%% [%5.1f, %5.1f]", 100 * q->rate,
             100 * q->rate_lo, 100 * q->rate_hi);
    fprintf(f, "%-8s %-6s %-11s %7s %7s %6g %5s %5ld  %-22s  %-26s %9.2f\n",
            q->cfg.domain, q->cfg.terrain, label(name, sizeof name, q),
            h, b, q->cfg.noise, cp, q->n, rate, vel, q->sim_mean);
  }
}

static void csv_num(FILE *f, double v) {
  char buf[32];
  mcp_exp_fmt_double(buf, sizeof buf, v);
  fprintf(f, ",%s", buf);
}

void mcp_exp_summary_csv(FILE *f, const mcp_exp_summary *s, long n) {
  fputs(
      "domain,terrain,planner,horizon,budget,noise,cp,duration,n,"
      "successes,success_rate,success_lo,success_hi,n_vel,vel_err_mean,"
      "vel_err_lo,vel_err_hi,sim_s_mean,wall_ms_mean,noise_samples,fall_tau,"
      "preset,terrain_error,terrain_fresh,state_error_pos,state_error_vel,model_error,"
      "world_model,ground_fix,map_fusion,edge_margin,world_samples,noise_share,falls,obstacle,"
      "short,unknown,model_id,model_id_sigma,state_kalman_gate,model_id_grid,model_id_params,"
      "foot_fusion,margin_shrink\n",
      f);
  for (long k = 0; k < n; k++) {
    const mcp_exp_summary *q = &s[k];
    char lab[48];
    fprintf(f, "%s,%s,%s", q->cfg.domain, q->cfg.terrain,
            mcp_exp_config_label(&q->cfg, lab, sizeof lab));
    csv_num(f, q->cfg.horizon);
    csv_num(f, q->cfg.budget);
    csv_num(f, q->cfg.noise);
    csv_num(f, q->cfg.cp);
    csv_num(f, q->cfg.duration);
    fprintf(f, ",%ld,%ld", q->n, q->successes);
    csv_num(f, q->rate);
    csv_num(f, q->rate_lo);
    csv_num(f, q->rate_hi);
    fprintf(f, ",%ld", q->n_vel);
    csv_num(f, q->vel_mean);
    csv_num(f, q->vel_lo);
    csv_num(f, q->vel_hi);
    csv_num(f, q->sim_mean);
    csv_num(f, q->wall_ms_mean);
    fprintf(f, ",%d", q->cfg.noise_samples);
    csv_num(f, q->cfg.fall_tau);
    const mcp_exp_config *c = &q->cfg;
    fprintf(f, ",%s", mcp_exp_preset_name(c->preset));
    csv_num(f, c->view.err.terrain);
    fprintf(f, ",%d", c->view.err.terrain_fresh);
    csv_num(f, c->view.err.state_pos);
    csv_num(f, c->view.err.state_vel);
    csv_num(f, c->view.err.model);
    fprintf(f, ",%s,%d,%d", c->world_model, c->view.ground_fix, c->view.map_fusion);
    csv_num(f, c->view.edge_margin);
    fprintf(f, ",%d", c->view.world_samples);
    csv_num(f, c->noise_share);
    fprintf(f, ",%ld,%ld,%ld,%ld", q->causes[MCP_EXP_CAUSE_FALL],
            q->causes[MCP_EXP_CAUSE_OBSTACLE], q->causes[MCP_EXP_CAUSE_SHORT],
            q->causes[MCP_EXP_CAUSE_UNKNOWN]);
    fprintf(f, ",%d", c->view.model_id);
    csv_num(f, c->view.model_id_sigma);
    csv_num(f, c->view.state_kalman_gate);
    fprintf(f, ",%d,%u,%d,%d", c->view.model_id_grid, c->view.model_id_params, c->view.foot_fusion,
            c->view.margin_shrink);
    fputc('\n', f);
  }
}

void mcp_exp_summary_md(FILE *f, const mcp_exp_summary *s, long n) {
  fputs(
      "| planner | terrain | horizon (s) | budget (sim. s/cycle) | noise (m/s) "
      "| trials | success rate (95 % CI) | velocity error, m/s (95 % CI) |\n"
      "|---|---|---:|---:|---:|---:|---|---|\n",
      f);
  for (long k = 0; k < n; k++) {
    const mcp_exp_summary *q = &s[k];
    char h[16], b[16], vel[64], name[224];
    param(h, sizeof h, q, q->cfg.horizon);
    param(b, sizeof b, q, q->cfg.budget);
    vel_text(vel, sizeof vel, q, 1);
    fprintf(f, "| %s | %s | %s | %s | %g | %ld | %.1f %% (%.1f-%.1f) | %s |\n",
            label(name, sizeof name, q), q->cfg.terrain, h, b,
            q->cfg.noise, q->n, 100 * q->rate, 100 * q->rate_lo,
            100 * q->rate_hi, vel);
  }
}

#!/usr/bin/env bash
# `make install` into a scratch DESTDIR, then build and run a small program
# against the installed headers and library through pkg-config, as a
# robot's own software would.
set -eu
dest=$(mktemp -d)
trap 'rm -rf "$dest"' EXIT
# The plain build, even when called from a sanitizer run of make test.
unset MAKEFLAGS MAKELEVEL MFLAGS
make --no-print-directory -s install SANITIZE= BUILD=build DESTDIR="$dest" PREFIX=/opt/mcplan >/dev/null
pc="$dest/opt/mcplan/lib/pkgconfig"
cat >"$dest/use.c" <<'C'
#include <stdio.h>
#include <mcplan/planner.h>
#include <mcplan/runtime.h>
int main(void) {
  mcp_world_cfg wc = {"biped2d", "gaps", 1, NULL};
  char why[128];
  mcp_world *w = mcp_world_create(&wc, why, sizeof why);
  if (!w) return 1;
  const mcp_domain *d = mcp_world_domain(w);
  mcp_planner_cfg cfg;
  mcp_planner_cfg_default(&cfg, MCP_PLANNER_MCDS);
  cfg.budget = 3;
  static _Alignas(64) unsigned char buf[1 << 24], state[4096];
  size_t need = mcp_planner_size(&cfg, d);
  mcp_planner *p = need <= sizeof buf ? mcp_planner_init(&cfg, d, buf, need, NULL) : NULL;
  if (!p || d->state_size > sizeof state) return 1;
  mcp_world_start(w, state);
  int a;
  mcp_cycle_stats st;
  if (mcp_planner_plan(p, state, d->default_action, NULL, &a, &st)) return 1;
  printf("%s\n", d->action_names[a]);
  mcp_world_free(w);
  return 0;
}
C
# pkg-config's prefix is the install prefix; point it into DESTDIR.
flags=$(PKG_CONFIG_PATH="$pc" pkg-config --define-prefix --cflags --libs mcplan)
cc -std=c11 "$dest/use.c" $flags -o "$dest/use"
"$dest/use" >/dev/null
test -x "$dest/opt/mcplan/bin/mcplan-run"
echo "install ok"

#!/usr/bin/env bash
# `make install` into a scratch DESTDIR, then build and run small programs
# against the installed headers and libraries through pkg-config, as a
# robot's own software would: one on libmcplan-core alone (neither MuJoCo
# nor LCM on its link line), one on the whole set; then the installed
# mcplan-run walks Cassie from another directory (models found relative to
# the program), and a missing model names every path tried. The worlds a
# program opens by name are the list it hands in (mcp_world_use), so the
# order of the libraries on its link line changes nothing, and no symbol is
# defined by two libraries.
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
#include <mcplan/version.h>
#ifdef WITH_CASSIE
#include <mcplan/runtime_cassie.h>
#endif
int main(int argc, char **argv) {
#ifdef WITH_CASSIE
  if (mcp_world_use(mcp_world_kinds_cassie())) return 1;
#endif
  if (argc > 2) { puts(MCP_VERSION); return 0; }
  mcp_world_cfg wc = {argc > 1 ? argv[1] : "biped2d", NULL, 1, NULL};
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
pc_flags() { PKG_CONFIG_PATH="$pc" pkg-config --define-prefix "$@"; }
core_libs=$(pc_flags --libs mcplan-core)
case " $core_libs " in
  *mujoco*|*lcm*) echo "mcplan-core links MuJoCo or LCM: $core_libs"; exit 1 ;;
esac
# The planar biped on the core library alone: if anything it pulls in
# needed MuJoCo or LCM, this link fails.
cc -std=c11 "$dest/use.c" $(pc_flags --cflags mcplan-core) $core_libs -o "$dest/use-core"
[ "$("$dest/use-core")" != "" ] || { echo "core-only program printed no action"; exit 1; }
if "$dest/use-core" cassie 2>/dev/null; then
  echo "core-only program knows cassie"; exit 1
fi
# The whole set: every world, Cassie included, with the libraries in
# pkg-config's order and in the other order (a group, so that either
# resolves); both know cassie, since the list is handed in.
cc -std=c11 -DWITH_CASSIE "$dest/use.c" $(pc_flags --cflags --libs mcplan) -o "$dest/use"
"$dest/use" >/dev/null
"$dest/use" cassie >/dev/null || { echo "mcplan.pc program cannot make a Cassie world"; exit 1; }
lib="$dest/opt/mcplan/lib"
cc -std=c11 -DWITH_CASSIE "$dest/use.c" $(pc_flags --cflags mcplan-core) -Wl,--start-group \
  "$lib/libmcplan-core.a" "$lib/libmcplan-cassie.a" -Wl,--end-group -lmujoco -lpthread -lm \
  -o "$dest/use-core-first"
"$dest/use-core-first" cassie >/dev/null || { echo "core-first link cannot make a Cassie world"; exit 1; }
# The Cassie library without the call: core's list, cassie refused.
cc -std=c11 "$dest/use.c" $(pc_flags --cflags --libs mcplan-cassie) -o "$dest/use-no-list"
if "$dest/use-no-list" cassie 2>/dev/null; then
  echo "a program that handed in no list knows cassie"; exit 1
fi
# No global symbol is defined in two installed libraries.
dups=$(for a in "$lib"/libmcplan-*.a; do nm -g --defined-only "$a" 2>/dev/null; done |
       awk 'NF == 3 {print $3}' | sort | uniq -d)
[ -z "$dups" ] || { echo "defined in two libraries: $dups"; exit 1; }
# The header's version is the Makefile's (the pkg-config files carry it).
[ "$("$dest/use" biped2d version)" = "$(pc_flags --modversion mcplan-core)" ] ||
  { echo "MCP_VERSION is not the Makefile's VERSION"; exit 1; }
bin="$dest/opt/mcplan/bin"
test -x "$bin/mcplan-run"
test ! -e "$bin/mcplan-cassie-walk"
# Installed programs use public headers only: each one's source includes
# no header of ours but mcplan/*.h, and each of those is installed.
for p in "$bin"/*; do
  src=src/apps/$(basename "$p").c
  [ -f "$src" ] || { echo "installed $p has no source $src"; exit 1; }
  bad=$(grep -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$src" | grep -v '"mcplan/' || true)
  [ -z "$bad" ] || { echo "$src (installed) includes private headers: $bad"; exit 1; }
  for h in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\(mcplan\/[^"]*\)".*/\1/p' "$src"); do
    [ -f "$dest/opt/mcplan/include/$h" ] || { echo "$src includes $h, which is not installed"; exit 1; }
  done
done
# The LCM nodes from the installed header and libraries alone.
cat >"$dest/use-lcm.c" <<'C'
#include <stdio.h>
#include <mcplan/lcm.h>
int main(int argc, char **argv) {
  mlcm_pnode_cfg pc;
  mlcm_snode_cfg sc;
  char err[256];
  mlcm_pnode_cfg_default(&pc);
  mlcm_snode_cfg_default(&sc);
  if (mlcm_cli_parse(&pc.opts, &pc.lcm, NULL, NULL, argc, argv, err, sizeof err)) return 1;
  printf("%s %g\n", pc.lcm.ch_state, pc.lcm.fault.drop);
  return 0;
}
C
cc -std=c11 "$dest/use-lcm.c" $(pc_flags --cflags --libs mcplan) -o "$dest/use-lcm"
[ "$("$dest/use-lcm" --fault-drop 0.25)" = "MCPLAN_STATE 0.25" ] || { echo "LCM program on the installed header failed"; exit 1; }
# A Cassie run of the installed program from an unrelated directory (no
# ./models there): the model comes from ../share/mcplan/models.
mkdir -p "$dest/elsewhere"
out=$(cd "$dest/elsewhere" && "$bin/mcplan-run" --domain cassie --planner mcds \
        --budget 2 --duration 0.9 --json) || { echo "installed Cassie run failed"; exit 1; }
case "$out" in *'"cycles": 3'*) ;; *) echo "installed Cassie run: $out"; exit 1 ;; esac
# MCPLAN_MODEL_DIR overrides; a missing model names each path tried.
if err=$(cd "$dest/elsewhere" && MCPLAN_MODEL_DIR="$dest/none" "$bin/mcplan-run" \
           --domain cassie --duration 0.3 2>&1); then
  echo "a missing MCPLAN_MODEL_DIR was not an error"; exit 1
fi
case "$err" in *"$dest/none/cassie.xml"*MCPLAN_MODEL_DIR*) ;; *) echo "message: $err"; exit 1 ;; esac
mv "$dest/opt/mcplan/share/mcplan/models" "$dest/models-away"
rc=0
err=$(cd "$dest/elsewhere" && "$bin/mcplan-run" --domain cassie --duration 0.3 2>&1) || rc=$?
[ "$rc" = 2 ] || { echo "missing model: exit $rc, not 2: $err"; exit 1; }
case "$err" in
  *"models/cassie.xml"*"$bin/../share/mcplan/models/cassie.xml"*--model*MCPLAN_MODEL_DIR*) ;;
  *) echo "missing model message: $err"; exit 1 ;;
esac
(cd "$dest/elsewhere" && MCPLAN_MODEL_DIR="$dest/models-away" "$bin/mcplan-run" \
   --domain cassie --budget 2 --duration 0.3 >/dev/null) || { echo "MCPLAN_MODEL_DIR not used"; exit 1; }
echo "install ok"

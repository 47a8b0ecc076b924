#!/usr/bin/env bash
# make spy-shot: lcm-spy with the plan view plugin, under xvfb, on a
# lockstep run of mcplan-sim against mcplan-planner in a private network
# namespace (lcm-netns.sh); java/mcplan/spy/Shot.java opens the plugin the
# way lcm-spy's channel menu does, takes a screenshot when the run ends and
# checks that the ground, the robot and the plan are drawn where the
# messages put them.
#   tools/spy-shot.sh [BUILD [OUT.png [DOMAIN]]]   DOMAIN: biped2d (default)
# SPY_SHOT_REALTIME=1: the world paced in real time (3.3 cycles a second)
# and the planner with its deadline, instead of lockstep.
# Exit status: 0 every check passed, 1 a check failed, 77 no namespace.
set -u
here=$(cd "$(dirname "$0")" && pwd)
B=${1:-${BUILD:-build}}
out=${2:-$B/spy-plan.png}
domain=${3:-biped2d}
# Namespace, $tmp and cleanup of $pids (tools/lib-lcm.sh).
lcm_args=("$B" "$out" "$domain")
lcm_name=spy-shot
lcm_tmp=/tmp/mcplan-spy-shot
. "$here/lib-lcm.sh"
for f in "$B/mcplan-sim" "$B/mcplan-planner" "$B/gen/mcplan_lcmtypes.jar" "$B/gen/mcplan-spy.jar"; do
  [ -e "$f" ] || { echo "spy-shot: $f missing (make all first)" >&2; exit 1; }
done

case "$domain" in
  biped2d)
    # Seed 7's gaps; the run stops at 7.5 s, as the body nears the third
    # gap, so the last plan shows what MCDS intends over it.
    world="--domain biped2d --terrain gaps --terrain-seed 7 --seed 7"
    plan="--planner mcds --budget 30 --horizon 3"
    duration=${SPY_SHOT_DURATION:-7.5} ;;
  cassie)
    world="--domain cassie --terrain course --terrain-seed 3 --seed 3"
    plan="--planner mcds --budget 1.5 --horizon 1.5"
    duration=${SPY_SHOT_DURATION:-3} ;;
  *) echo "spy-shot: unknown domain '$domain'" >&2; exit 2 ;;
esac

pace=--lockstep deadline=--no-deadline
[ -n "${SPY_SHOT_REALTIME:-}" ] && pace= && deadline=
"$B/mcplan-planner" $world $plan $deadline >"$tmp/planner.out" 2>"$tmp/planner.err" &
pids+=($!)
for _ in $(seq 100); do grep -q listening "$tmp/planner.err" && break; sleep 0.05; done

cp=/usr/share/java/lcm.jar
[ -f /usr/share/java/jchart2d.jar ] && cp=$cp:/usr/share/java/jchart2d.jar
cp=$cp:$B/gen/mcplan_lcmtypes.jar:$B/gen/mcplan-spy.jar
xvfb-run -a -s "-screen 0 1280x800x24" java -Djava.net.preferIPv4Stack=true -Xmx256m \
  -cp "$cp" mcplan.spy.Shot "$out" "$tmp/done" 120 >"$tmp/shot.out" 2>"$tmp/shot.err" &
shot=$!
pids+=($shot)

# A first short run, so lcm-spy learns the plan channel and the plugin is
# opened on it; then the run the picture shows (a new run id: the view
# starts its path again and hears that run's terrain message).
for _ in $(seq 300); do grep -qs "plugin opened" "$tmp/shot.out" && break
  "$B/mcplan-sim" $world $plan --duration 0.6 $pace >/dev/null 2>&1
  sleep 0.2
done
t0=$(date +%s.%N)
"$B/mcplan-sim" $world $plan --duration "$duration" $pace --json \
  >"$tmp/sim.json" 2>"$tmp/sim.err"
rc=$?
t1=$(date +%s.%N)
sleep 0.3
touch "$tmp/done"
wait "$shot"
src=$?
grep -v -e ClassDiscoverer -e "^ *jar: " -e "^ *class: " "$tmp/shot.out" | sed "s/^/  /"
grep -v -e "^Found" -e "^Debug" -e plugins -e "^$" "$tmp/shot.err" | sed 's/^/  java: /' | head -20
echo "  world: $(sed -e 's/.*"cycles": \([0-9]*\).*/\1/' "$tmp/sim.json") cycles in" \
     "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s (${pace:-real time}; status $rc)"
[ "$rc" = 0 ] && [ "$src" = 0 ] && [ -s "$out" ]

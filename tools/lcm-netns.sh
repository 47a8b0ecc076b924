#!/usr/bin/env bash
# Runs a command in a private network namespace with multicast on the
# loopback device, so LCM traffic (UDP multicast, TTL 0) stays inside it and
# several runs on one machine never hear each other.
#   tools/lcm-netns.sh CMD [ARGS...]
# Needs unshare(1) and ip(8) and the right to create a network namespace
# (root, or an unprivileged user namespace: the script tries both).
set -eu
if [ "${MCPLAN_NETNS_INSIDE:-}" = 1 ]; then
  ip link set lo up
  ip link set lo multicast on
  ip route add 224.0.0.0/4 dev lo 2>/dev/null || true
  unset MCPLAN_NETNS_INSIDE
  exec "$@"
fi
[ $# -ge 1 ] || { echo "usage: $0 CMD [ARGS...]" >&2; exit 2; }
export MCPLAN_NETNS_INSIDE=1
if unshare -n true 2>/dev/null; then
  exec unshare -n bash "$0" "$@"
fi
exec unshare -r -n bash "$0" "$@"

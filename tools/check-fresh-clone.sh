#!/usr/bin/env bash
# What a new user does first, on a clean clone of the committed tree:
# `make demo` must work as the very first command (it installs missing
# packages, builds and runs), and afterwards make must have nothing left to
# do: a second `make` builds nothing, nor does building the tests twice.
# Run by .ci/run; on failure it prints what make would still build.
set -eu
src=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
git clone -q "$src" "$dir/mcplan"
cd "$dir/mcplan"
unset MAKEFLAGS MAKELEVEL MFLAGS
if ! make demo >demo.log 2>&1; then
  tail -n 30 demo.log
  echo "fresh clone: make demo failed as the first command"
  exit 1
fi
grep -q 'walked the whole 30.0 s' demo.log || {
  tail -n 5 demo.log; echo "fresh clone: make demo did not walk the whole run"; exit 1; }
# make -q: exit 0 only when every goal is up to date.
if ! make -q all; then
  echo "fresh clone: a second make after make demo would run:"
  make -n all | head -n 20
  exit 1
fi
make -s -j2 test-build >/dev/null
goals="all $(ls -d build/tests/test_* build/cross/*/episode)"
# shellcheck disable=SC2086
if ! make -q $goals; then
  echo "fresh clone: make after make test-build would run:"
  # shellcheck disable=SC2086
  make -n $goals | head -n 20
  exit 1
fi
echo "fresh clone ok: make demo first, then nothing left to build"

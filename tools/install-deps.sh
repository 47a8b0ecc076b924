#!/usr/bin/env bash
# Installs the Debian packages mcplan builds, tests and demos with.
# Idempotent: does nothing when everything is present, so `make test`
# can call it every time.
set -eu
pkgs="build-essential pkg-config libmujoco-dev libmujoco-samples liblcm-dev
liblcm-bin liblcm-java libcmocka-dev default-jdk-headless gnuplot-nox xvfb
valgrind clang iproute2 parallel libjchart2d-java libglfw3-dev zlib1g-dev xauth
libgl1-mesa-dri python3 python3-venv slurm-wlm munge libclang-rt-14-dev gcc-aarch64-linux-gnu
gcc-arm-linux-gnueabihf libc6-dev-arm64-cross libc6-dev-armhf-cross qemu-user"
missing=""
for p in $pkgs; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
    || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" != 0 ]; then
  echo "install-deps: missing Debian packages:$missing" >&2
  echo "install-deps: run as root (or: sudo apt-get install$missing)" >&2
  exit 1
fi
echo "install-deps: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# shellcheck disable=SC2086
apt-get install -y -qq --no-install-recommends $missing >/dev/null

#!/usr/bin/env bash
# Installs every Debian package this project needs to build, test, run and plot.
# Idempotent: when everything is already present it prints nothing and exits 0.
# Needs root (or sudo) only when something is missing.
#
# usage: deploy/setup.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # help_if_asked
help_if_asked "$@"

PACKAGES=(
  cmake g++ make git pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen
  libeigen3-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox python3 procps
  openssl libssl-dev
  clang-14 libclang-rt-14-dev
  libcpp-httplib-dev                 # ground_station serve (docs/dashboard.md)
  chromium nodejs                    # the browser tests (label browser; deploy/setup_browser.sh)
  cyclonedds-dev cyclonedds-tools   # the interop tier: a Cyclone DDS peer, idlc (docs/interop.md)
)
# npm: Debian's package, unless a node that brings its own npm is installed
# (NodeSource's nodejs conflicts with Debian's npm).
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "setup: missing packages (${missing[*]}) and not root; run as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

#!/usr/bin/env bash
# The deploy tier's needs on top of deploy/setup.sh: Docker (Debian's
# docker.io, docker-compose), debootstrap (a base image without a registry),
# fastdds-tools (the Discovery Server), python3-yaml (deployment files),
# iproute2 and util-linux (network and
# IPC namespaces). Installs what is missing and starts a Docker daemon if none
# answers (dockerd --iptables=false, log in /var/log/quadswarm/dockerd.log).
# Needs root; without it, it says what is missing and exits 0: the deploy
# tests then skip with the reason.
#
# usage: deploy/setup_deploy.sh
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # help_if_asked
help_if_asked "$@"
PACKAGES=(docker.io docker-compose debootstrap fastdds-tools iproute2 util-linux tar python3-yaml)
DOCKER=/usr/bin/docker
missing=()
for pkg in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if [ "$(id -u)" -ne 0 ]; then
  [ ${#missing[@]} -eq 0 ] || echo "setup_deploy: not root; missing ${missing[*]}: the deploy tests will skip" >&2
  exit 0
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup_deploy: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  { apt-get update -qq && apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; } \
    || echo "setup_deploy: apt-get install failed; the tests that need ${missing[*]} will skip" >&2
fi
[ -x "$DOCKER" ] || exit 0
if ! timeout 10 "$DOCKER" info >/dev/null 2>&1; then
  mkdir -p /var/log/quadswarm
  echo "setup_deploy: starting dockerd --iptables=false (log /var/log/quadswarm/dockerd.log)" >&2
  setsid dockerd --iptables=false > /var/log/quadswarm/dockerd.log 2>&1 < /dev/null &
  for _ in $(seq 60); do timeout 5 "$DOCKER" info >/dev/null 2>&1 && break; sleep 0.5; done
  timeout 10 "$DOCKER" info >/dev/null 2>&1 || echo "setup_deploy: dockerd did not come up (see the log); the container test will skip" >&2
fi
exit 0

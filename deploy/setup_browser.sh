#!/usr/bin/env bash
# The browser tests' one npm package: puppeteer-core (no browser of its own;
# the tests drive Debian's /usr/bin/chromium), installed into a cache folder
# outside the repository, ${SWARM_NPM_DIR:-~/.cache/quadswarm/npm}. Idempotent
# and quiet when it is there. Without npm or the registry it says so and exits
# 0: the browser tests then skip with that reason (tests/browser/).
#
# usage: deploy/setup_browser.sh
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # help_if_asked
help_if_asked "$@"
VERSION=24.9.0   # the newest puppeteer-core that runs on Debian 12's node 18 (engines: node >= 18)
DIR="${SWARM_NPM_DIR:-${HOME:-/root}/.cache/quadswarm/npm}"
have="$(node -p "require('$DIR/node_modules/puppeteer-core/package.json').version" 2>/dev/null || true)"
[ "$have" = "$VERSION" ] && exit 0
command -v npm >/dev/null 2>&1 || { echo "setup_browser: no npm (deploy/setup.sh installs it); the browser tests will skip" >&2; exit 0; }
mkdir -p "$DIR"
echo "setup_browser: installing puppeteer-core@$VERSION into $DIR" >&2
# --ignore-scripts: nothing runs at install time (puppeteer-core downloads nothing anyway).
if ! PUPPETEER_SKIP_DOWNLOAD=1 npm install --prefix "$DIR" --no-audit --no-fund --ignore-scripts --loglevel error \
     "puppeteer-core@$VERSION" >&2; then
  echo "setup_browser: npm could not install puppeteer-core; the browser tests will skip" >&2
fi
exit 0

#!/usr/bin/env bash
# The MCAP export's npm packages (deploy/export_mcap.sh): @mcap/core, the MCAP
# library Foxglove keeps, to write run.mcap; and for its test the decoders
# Foxglove itself uses, @foxglove/rosmsg and @foxglove/rosmsg2-serialization,
# to read the messages back as Foxglove would. Installed into a cache folder
# outside the repository, ${SWARM_NPM_DIR:-~/.cache/quadswarm/npm} (the
# browser tests' folder, deploy/setup_browser.sh). Idempotent and quiet when
# they are there. Without npm or the registry it says so and exits 0: the
# export then stops with that reason and its test skips.
set -uo pipefail
case "${1:-}" in
  -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; echo "usage: deploy/setup_mcap.sh"; exit 0;;
  "") ;;
  *) echo "setup_mcap: no arguments (see --help)" >&2; exit 2;;
esac
# Versions tried with Debian 12's node 18 and node 20.
PACKAGES=("@mcap/core@2.2.2" "@foxglove/rosmsg@5.0.5" "@foxglove/rosmsg2-serialization@3.1.0")
DIR="${SWARM_NPM_DIR:-${HOME:-/root}/.cache/quadswarm/npm}"
missing=()
for p in "${PACKAGES[@]}"; do
  name="${p%@*}"; version="${p##*@}"
  have="$(node -p "require('$DIR/node_modules/$name/package.json').version" 2>/dev/null || true)"
  [ "$have" = "$version" ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
command -v npm >/dev/null 2>&1 || { echo "setup_mcap: no npm (deploy/setup.sh installs it); the MCAP export is unavailable" >&2; exit 0; }
mkdir -p "$DIR"
echo "setup_mcap: installing ${missing[*]} into $DIR" >&2
# --ignore-scripts: nothing runs at install time (none of them needs a script).
if ! npm install --prefix "$DIR" --no-audit --no-fund --ignore-scripts --loglevel error "${missing[@]}" >&2; then
  echo "setup_mcap: npm could not install ${missing[*]}; the MCAP export is unavailable" >&2
fi
exit 0

#!/usr/bin/env bash
# Builds the quadswarm image (deploy/container/Dockerfile) and prints its size.
#
#   deploy/container/build_image.sh                      # Release build inside the image, base debian:bookworm-slim
#   deploy/container/build_image.sh --local-base         # base made from Debian's archive (no registry needed)
#   deploy/container/build_image.sh --prebuilt build     # reuse executables of an existing build (fast; CI)
#
# Options: --tag NAME (default quadswarm:latest), --base IMAGE, --local-base,
# --prebuilt BUILD_DIR, --network MODE (passed to docker build; default host,
# so apt in the build reaches the archive also under dockerd --iptables=false).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"  # ROOT, die, need_value, show_usage
swarm_script build_image
TAG=quadswarm:latest; BASE=""; PREBUILT=""; NETWORK=host
# Debian's docker.io client when present (matches its daemon; has BuildKit built in).
DOCKER="${DOCKER:-$(command -v /usr/bin/docker || echo docker)}"
while [ $# -gt 0 ]; do
  case "$1" in
    --tag) need_value "$@"; TAG="$2"; shift 2;;
    --base) need_value "$@"; BASE="$2"; shift 2;;
    --local-base) BASE="$("$ROOT/deploy/container/make_base.sh")"; shift;;
    --prebuilt) need_value "$@"; PREBUILT="$2"; shift 2;;
    --network) need_value "$@"; NETWORK="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
ARGS=(--network "$NETWORK" -t "$TAG" -f deploy/container/Dockerfile)
[ -n "$BASE" ] && ARGS+=(--build-arg "BASE=$BASE")
CONTEXT="$ROOT"
if [ -n "$PREBUILT" ]; then
  for exe in sim_world/sim_world agents/agent ground_station/ground_station; do
    [ -x "$PREBUILT/$exe" ] || die "$PREBUILT/$exe not found (build first)"
  done
  [ -x /usr/bin/fast-discovery-server ] || die "/usr/bin/fast-discovery-server not found (apt-get install fastdds-tools)"
  # A small context: what the runtime stage copies, plus the stripped executables.
  CONTEXT="$(mktemp -d)"; trap 'rm -rf "$CONTEXT"' EXIT
  mkdir -p "$CONTEXT/deploy/container/prebuilt"
  cp -r "$ROOT/deploy/scenarios" "$CONTEXT/deploy/"
  cp "$ROOT/deploy/container/Dockerfile" "$ROOT/deploy/container/entrypoint.sh" "$CONTEXT/deploy/container/"
  for exe in sim_world/sim_world agents/agent ground_station/ground_station; do
    strip --strip-unneeded -o "$CONTEXT/deploy/container/prebuilt/$(basename "$exe")" "$PREBUILT/$exe"
  done
  cp /usr/bin/fast-discovery-server "$CONTEXT/deploy/container/prebuilt/"
  ARGS+=(--build-arg BINARIES=prebuilt)
fi
# BuildKit builds only the stages the target needs: the builder stage is
# skipped with --prebuilt, the prebuilt stage (absent from a source context)
# without it. Docker >= 23 uses it by default; Debian 12's docker.io needs this.
export DOCKER_BUILDKIT=1
ARGS+=(--progress plain)
cd "$CONTEXT"
"$DOCKER" build "${ARGS[@]}" . >&2
size=$("$DOCKER" image inspect -f '{{.Size}}' "$TAG")
echo "build_image: $TAG is $((size / 1000000)) MB ($size bytes)" >&2
echo "$TAG"

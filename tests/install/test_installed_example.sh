#!/usr/bin/env bash
# examples/my_law against the INSTALLED tree: cmake --install into a temporary
# prefix, configure the example with only CMAKE_PREFIX_PATH pointing there
# (no include path into this source or build tree), build it, and fly it on
# paper_delta with deploy/run_swarm.sh --agent-exe until the formation settles.
#   test_installed_example.sh BUILD_DIR SOURCE_DIR DOMAIN
set -uo pipefail
BUILD="$1"; SRC="$2"; DOMAIN="$3"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$BUILD" --prefix "$TMP/prefix" > "$TMP/install.log" 2>&1 || { tail -20 "$TMP/install.log"; fail "cmake --install"; }
[ -f "$TMP/prefix/lib/cmake/quadswarm/quadswarmConfig.cmake" ] || fail "no package config installed"
LAUNCHER=()
command -v ccache > /dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$SRC/examples/my_law" -B "$TMP/build" -DCMAKE_PREFIX_PATH="$TMP/prefix" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON "${LAUNCHER[@]}" > "$TMP/configure.log" 2>&1 || { tail -20 "$TMP/configure.log"; fail "configure"; }
cmake --build "$TMP/build" -j2 > "$TMP/build.log" 2>&1 || { tail -30 "$TMP/build.log"; fail "build"; }
# Headers from the prefix only: no -I into the source or the build tree.
if grep -oE -- "-I *[^ ]+|-isystem *[^ ]+" "$TMP/build/compile_commands.json" | grep -qE "$SRC|$BUILD"; then
  fail "the example compiled with an include path into the source or build tree"
fi
"$TMP/build/my_law_agent" --help | grep -q "my_law_agent" || fail "--help does not name the example"
echo "built against $TMP/prefix; flying paper_delta"
"$SRC/deploy/run_swarm.sh" "$SRC/deploy/scenarios/paper_delta.yaml" --agent-exe "$TMP/build/my_law_agent" \
  --build-dir "$BUILD" --domain "$DOMAIN" --until-settled --duration 150 --run-dir "$TMP/run" --quiet
rc=$?
[ $rc -eq 0 ] || { tail -5 "$TMP/run"/*.log; fail "run_swarm.sh with the example agent ended with $rc"; }
grep -o "\"settled_at_s\": *[0-9.]*" "$TMP/run/summary.json" || fail "no settle time in summary.json"
echo "PASS"

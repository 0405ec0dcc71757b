#!/usr/bin/env bash
# deploy/make_pki.sh --owner 10001 gives each participant folder to the
# container image's user (deploy/container/Dockerfile), so the secured compose
# run of docs/deployment.md reads its keys. Checked as that user, uid 10001,
# outside a container (setpriv): without --owner sim_world stops on the
# unreadable key.pem; with it the credentials check passes and sim_world
# flies. Needs root (chown, setpriv); skipped (77) otherwise. DDS domain 191.
#   tests/security/test_pki_owner.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
BUILD="$1"; SRC="$2"; DOMAIN=191; USER_ID=10001
[ "$(id -u)" -eq 0 ] || { echo "skipped: needs root (chown to uid $USER_ID, setpriv)"; exit 77; }
command -v setpriv >/dev/null || { echo "skipped: no setpriv (util-linux)"; exit 77; }
TMP="$(mktemp -d)"; trap 'rm -rf "$TMP"' EXIT
chmod 755 "$TMP"  # as on a host: the user reaches its folder (a bind mount needs no path)
SCENARIO="$TMP/paper_delta.yaml"; cp "$SRC/deploy/scenarios/paper_delta.yaml" "$SCENARIO"; chmod 644 "$SCENARIO"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAILED: $1"; fail=1; fi; }
as_user() { setpriv --reuid "$USER_ID" --regid "$USER_ID" --clear-groups "$@"; }
fly() {  # credentials folder -> sim_world's exit code; its output in $TMP/fly.log
  as_user "$BUILD/sim_world/sim_world" "$SCENARIO" --domain "$DOMAIN" --security "$1" --clock realtime \
    --duration 0.05 --start-timeout 0 --log-level warn > "$TMP/fly.log" 2>&1
}

# Negative control: the folders as make_pki.sh leaves them without --owner.
SWARM_BUILD_DIR="$BUILD" "$SRC/deploy/make_pki.sh" "$SCENARIO" "$TMP/plain" > "$TMP/plain.log" 2>&1 ||
  { cat "$TMP/plain.log"; exit 1; }
chmod 755 "$TMP/plain"
fly "$TMP/plain/sim_world"; rc=$?
check "without --owner uid $USER_ID cannot read key.pem (exit 2, names the file)" \
  '[ $rc -eq 2 ] && grep -q "key.pem" "$TMP/fly.log"'
[ $rc -eq 2 ] || cat "$TMP/fly.log"

SWARM_BUILD_DIR="$BUILD" "$SRC/deploy/make_pki.sh" "$SCENARIO" "$TMP/pki" --owner "$USER_ID" > "$TMP/pki.log" 2>&1 ||
  { cat "$TMP/pki.log"; exit 1; }
chmod 755 "$TMP/pki"
for name in sim_world ground_station observer agent_1 agent_2 agent_3; do
  d="$TMP/pki/$name"
  check "$name: folder $USER_ID:$USER_ID mode 700" '[ "$(stat -c "%u:%g %a" "$d")" = "$USER_ID:$USER_ID 700" ]'
  check "$name: key.pem $USER_ID:$USER_ID mode 600" '[ "$(stat -c "%u:%g %a" "$d/key.pem")" = "$USER_ID:$USER_ID 600" ]'
  check "$name: every file is the user's" '[ -z "$(find "$d" ! -uid "$USER_ID")" ]'
  check "$name: uid $USER_ID reads key.pem as a key" 'as_user openssl pkey -in "$d/key.pem" -noout 2>/dev/null'
done
check "ca/ stays the caller's (uid 0, mode 700)" '[ "$(stat -c "%u %a" "$TMP/pki/ca")" = "0 700" ]'
check "uid $USER_ID cannot read the CA's key" '! as_user cat "$TMP/pki/ca/identity_ca.key" >/dev/null 2>&1'
fly "$TMP/pki/sim_world"; rc=$?
check "as uid $USER_ID sim_world passes the credentials check and flies (exit 0)" '[ $rc -eq 0 ]'
[ $rc -eq 0 ] || cat "$TMP/fly.log"

# compose_for.sh warns about credentials the image's user cannot read.
"$SRC/deploy/compose_for.sh" "$SCENARIO" --security "$TMP/plain" > /dev/null 2> "$TMP/compose_plain.err"
check "compose_for.sh warns about keys not owned by uid $USER_ID" 'grep -q -- "--owner $USER_ID" "$TMP/compose_plain.err"'
"$SRC/deploy/compose_for.sh" "$SCENARIO" --security "$TMP/pki" > /dev/null 2> "$TMP/compose_owned.err"
check "compose_for.sh is quiet about keys given to uid $USER_ID" '[ ! -s "$TMP/compose_owned.err" ]'

# A bad value is one line and exit 2.
SWARM_BUILD_DIR="$BUILD" "$SRC/deploy/make_pki.sh" "$SCENARIO" "$TMP/bad" --owner swarm > "$TMP/bad.log" 2>&1; rc=$?
check "--owner swarm (not a number): exit 2, one line" '[ $rc -eq 2 ] && [ "$(wc -l < "$TMP/bad.log")" -eq 1 ]'
exit $fail

#!/usr/bin/env bash
# Makes the DDS Security credentials of a swarm (docs/security.md):
#   DIR/ca/                 identity CA and permissions CA (keys: keep them here, hand out nothing of it)
#   DIR/governance.xml      the domain's rules (unsigned source of DIR/<name>/governance.p7s)
#   DIR/<name>/             what participant <name> needs, and nothing else:
#       identity_ca.pem permissions_ca.pem   the two CA certificates
#       cert.pem key.pem                     its identity (ECDSA P-256), signed by the identity CA
#       governance.p7s permissions.p7s       signed by the permissions CA (permissions.xml: readable copy)
# <name> is sim_world, ground_station, observer and agent_<id> for every vehicle
# id of the scenario. The permissions follow idl/swarm.idl (topic names are read
# from it): sim_world publishes the states, every vehicle's view, world info,
# events and the initial mission and reads every vehicle's commands; agent_<id>
# publishes its own vehicle's command topic (swarm/vehicle_<id>/command) and its
# status and reads its own vehicle's view, the mission and world info;
# ground_station publishes the mission and records; observer records only (its
# one writer is the recorder's acknowledgement).
#
# Re-running keeps every existing key and certificate (a changed scenario
# gets the missing participants) and rewrites governance and permissions.
#
# usage: deploy/make_pki.sh SCENARIO.yaml DIR [options]
#
#   --level encrypt|sign   encrypt (default): discovery, liveliness, submessages and data
#                          encrypted and authenticated (AES-GCM); sign: discovery,
#                          liveliness and every submessage authenticated (GMAC) but in
#                          plaintext (cheaper, no secrecy)
#   --domains MIN-MAX      DDS domain ids the governance and permissions cover (default 0-232)
#   --days N               validity of new certificates and of the permissions (default 3650)
#   --probes N             also probe_1 .. probe_N, allowed on topics probe/* only
#                          (bench/discovery_probe, for bench/security_cost.sh)
#   --owner UID[:GID]      give every participant folder (not ca/) to this user, folder mode
#                          700, key.pem 600: the user the process runs as must read its key.
#                          The container image's user is 10001 (deploy/container/Dockerfile);
#                          GID defaults to UID. Needs root (or CAP_CHOWN) unless UID is yours
#   -h, --help             this text
#
# Then: every executable takes --security DIR/<name> (or SWARM_SECURITY=DIR/<name>),
# e.g. build/agents/agent SCENARIO --ids 3 --security DIR/agent_3;
# deploy/run_swarm.sh SCENARIO --security DIR does it for a whole swarm.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
swarm_script make_pki

[ $# -ge 1 ] || usage_error
help_if_asked "$@"
[ $# -ge 2 ] || usage_error
SCENARIO="$1"; DIR="$2"; shift 2
LEVEL=encrypt; DOMAINS="0-232"; DAYS=3650; PROBES=0; OWNER=""
while [ $# -gt 0 ]; do
  case "$1" in
    --level) need_value "$@"; LEVEL="$2"; shift 2;;
    --domains) need_value "$@"; DOMAINS="$2"; shift 2;;
    --days) need_value "$@"; DAYS="$2"; shift 2;;
    --probes) need_value "$@"; PROBES="$2"; shift 2;;
    --owner) need_value "$@"; OWNER="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
# sign: every submessage (a DATA with its payload included) carries a GMAC
# tag, but the payload itself is not protected on its own (data NONE): Fast
# DDS 2.9's payload-level SIGN lost samples ("Error decoding encoded payload",
# thousands per paper_delta run), the submessage tag authenticates the same bytes.
case "$LEVEL" in encrypt) KIND=ENCRYPT; DATA_KIND=ENCRYPT;; sign) KIND=SIGN; DATA_KIND=NONE;;
  *) die "--level must be encrypt or sign (got '$LEVEL')";; esac
[[ "$DOMAINS" =~ ^([0-9]+)-([0-9]+)$ ]] && [ "${BASH_REMATCH[1]}" -le "${BASH_REMATCH[2]}" ] && [ "${BASH_REMATCH[2]}" -le 232 ] ||
  die "--domains must be MIN-MAX within 0-232 (got '$DOMAINS')"
DMIN="${BASH_REMATCH[1]}"; DMAX="${BASH_REMATCH[2]}"
[[ "$DAYS" =~ ^[1-9][0-9]*$ ]] || die "--days must be a whole number >= 1 (got '$DAYS')"
[[ "$PROBES" =~ ^[0-9]+$ ]] || die "--probes must be a whole number (got '$PROBES')"
if [ -n "$OWNER" ]; then
  [[ "$OWNER" =~ ^([0-9]+)(:([0-9]+))?$ ]] || die "--owner must be UID or UID:GID, numbers (got '$OWNER')"
  OWNER_UID="${BASH_REMATCH[1]}"; OWNER_GID="${BASH_REMATCH[3]:-${BASH_REMATCH[1]}}"
  [ "$(id -u)" -eq 0 ] || [ "$OWNER_UID" -eq "$(id -u)" ] ||
    die "--owner $OWNER: giving files to another user needs root (sudo deploy/make_pki.sh ... --owner $OWNER)"
fi
[ -f "$SCENARIO" ] || die "scenario file '$SCENARIO' not found"
command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"
read_scenario_ids "$SCENARIO"

# Topic names from the contract: `const string kTopicGoal = "swarm/mission/goal";`.
IDL="$ROOT/idl/swarm.idl"
topic() {
  local name
  name="$(sed -n "s/^const string $1 = \"\\([^\"]*\\)\";.*/\\1/p" "$IDL")"
  [ -n "$name" ] || die "constant $1 not found in $IDL"
  echo "$name"
}
T_STATE="$(topic kTopicSwarmState)"; T_STATUS="$(topic kTopicAgentStatus)"
T_GOAL="$(topic kTopicGoal)"; T_OBSTACLES="$(topic kTopicObstacles)"; T_FORMATION="$(topic kTopicFormation)"
T_EVENT="$(topic kTopicWorldEvent)"; T_INFO="$(topic kTopicWorldInfo)"; T_ACK="$(topic kTopicRecorderAck)"
T_BATCH="$(topic kTopicStateBatch)"; T_COMMAND_BATCH="$(topic kTopicCommandBatch)"
# Vehicle <id>'s topics: prefix + id + suffix ("swarm/vehicle_3/view").
T_VEHICLE="$(topic kTopicVehiclePrefix)"; T_VIEW_SUFFIX="$(topic kTopicViewSuffix)"; T_COMMAND_SUFFIX="$(topic kTopicCommandSuffix)"
view_topic() { echo "$T_VEHICLE$1$T_VIEW_SUFFIX"; }
command_topic() { echo "$T_VEHICLE$1$T_COMMAND_SUFFIX"; }
MISSION=("$T_GOAL" "$T_OBSTACLES" "$T_FORMATION")

mkdir -p "$DIR/ca" || die "cannot create $DIR/ca"
chmod 700 "$DIR/ca"
CA="$DIR/ca"
SUBJECT_BASE="/C=XX/O=quadswarm"

# A CA: key and self-signed certificate, made once.
make_ca() {  # name CN
  local key="$CA/$1.key" pem="$CA/$1.pem"
  [ -f "$key" ] && [ -f "$pem" ] && return 0
  openssl ecparam -name prime256v1 -genkey -noout -out "$key" 2>/dev/null
  chmod 600 "$key"
  openssl req -x509 -new -key "$key" -sha256 -days "$DAYS" -subj "$SUBJECT_BASE/CN=$2" \
    -addext basicConstraints=critical,CA:TRUE -out "$pem" 2>/dev/null ||
    die "openssl could not make $pem"
  echo "make_pki: made $2 ($pem)"
}
# A tag in the CA names tells two PKIs apart in messages ("issued by ... 3fa2c1d0").
TAG="$(openssl rand -hex 4)"
make_ca identity_ca "quadswarm identity CA $TAG"
make_ca permissions_ca "quadswarm permissions CA $TAG"

# A participant's identity: key and certificate signed by the identity CA, made once.
make_identity() {  # name
  local d="$DIR/$1"
  mkdir -p "$d"
  cp "$CA/identity_ca.pem" "$CA/permissions_ca.pem" "$d/"
  [ -f "$d/key.pem" ] && [ -f "$d/cert.pem" ] && return 0
  openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem" 2>/dev/null
  chmod 600 "$d/key.pem"
  openssl req -new -key "$d/key.pem" -subj "$SUBJECT_BASE/CN=$1" -out "$d/cert.csr" 2>/dev/null
  openssl x509 -req -in "$d/cert.csr" -CA "$CA/identity_ca.pem" -CAkey "$CA/identity_ca.key" -CAcreateserial \
    -sha256 -days "$DAYS" -out "$d/cert.pem" 2>/dev/null || die "openssl could not sign $d/cert.pem"
  rm -f "$d/cert.csr"
  echo "make_pki: made $1's identity ($d/cert.pem)"
}

sign() {  # in out
  openssl smime -sign -in "$1" -text -out "$2" -signer "$CA/permissions_ca.pem" -inkey "$CA/permissions_ca.key" ||
    die "openssl could not sign $1"
}

# ---- governance ---------------------------------------------------------------
# One rule for the domain range: no unauthenticated participant joins, every
# topic is read- and write-access-controlled, and discovery, liveliness,
# metadata (submessages) and data are protected at LEVEL (see --level).
cat > "$DIR/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated by deploy/make_pki.sh --level $LEVEL. Signed copy: <participant>/governance.p7s. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$DMIN</min><max>$DMAX</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$KIND</discovery_protection_kind>
      <liveliness_protection_kind>$KIND</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$KIND</metadata_protection_kind>
          <data_protection_kind>$DATA_KIND</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML

# ---- permissions ----------------------------------------------------------------
NOT_BEFORE="$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)"  # a day of clock skew between hosts
NOT_AFTER="$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)"
# One <allow_rule> per direction and set of topics. Access is decided by topic
# alone (each vehicle has its own command and view topics): every rule allows
# any partition ("*", which also matches the default, empty one), so no
# partition change of a permitted endpoint (publisher/subscriber QoS, mutable
# after creation) is ever refused by a peer. Fast DDS 2.9 re-checks a matched
# endpoint when its partitions change, and refusing one cut a secured
# simulator off from part of the swarm (docs/security.md); with topics as the
# boundary there is nothing to refuse. Topic names are fnmatch patterns (Fast
# DDS 2.9: fnmatch(pattern, name, FNM_NOESCAPE), so "*" also matches "/").
rule() {  # publish|subscribe TOPIC...
  local dir="$1"; shift
  echo "      <allow_rule>"
  echo "        <domains><id_range><min>$DMIN</min><max>$DMAX</max></id_range></domains>"
  echo "        <$dir>"
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
  echo "          <partitions><partition>*</partition></partitions>"
  echo "        </$dir>"
  echo "      </allow_rule>"
}
grant() {  # name rules...
  local name="$1" subject
  subject="$(openssl x509 -in "$DIR/$name/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject= *//')"
  cat <<XML
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity><not_before>$NOT_BEFORE</not_before><not_after>$NOT_AFTER</not_after></validity>
XML
  cat
  echo "      <default>DENY</default>"
  echo "    </grant>"
}
write_permissions() {  # name (rules on stdin)
  local d="$DIR/$1"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<!-- Generated by deploy/make_pki.sh from idl/swarm.idl. Signed copy: permissions.p7s. -->"
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo "  <permissions>"
    grant "$1"
    echo "  </permissions>"
    echo "</dds>"
  } > "$d/permissions.xml"
  sign "$d/permissions.xml" "$d/permissions.p7s"
  sign "$DIR/governance.xml" "$d/governance.p7s"
}

# What a recorder reads (ground_station record): states (the live stream, which
# the dashboard shows, and the batches it records), statuses, events, the world
# info and the mission; it acknowledges ticks in lockstep.
recorder_rules() {
  rule subscribe "$T_STATE" "$T_BATCH" "$T_STATUS" "$T_EVENT" "$T_INFO" "${MISSION[@]}"
  rule publish "$T_ACK"
}

# sim_world: every vehicle's view and command topic, by pattern
# ("swarm/vehicle_*/view"), so the credentials fit any scenario. The command
# batch (swarm/command_batch) only to read: no agent may publish it, a secured
# swarm runs one vehicle per agent process.
make_identity sim_world
{
  rule publish "$T_STATE" "$T_BATCH" "$T_EVENT" "$T_INFO" "$(view_topic '*')" "${MISSION[@]}"
  rule subscribe "$(command_topic '*')" "$T_COMMAND_BATCH" "$T_ACK" "${MISSION[@]}"
} | write_permissions sim_world

make_identity ground_station
{
  recorder_rules
  rule publish "${MISSION[@]}"
} | write_permissions ground_station

make_identity observer
recorder_rules | write_permissions observer

# agent_<id>: its own vehicle's view and command topics, literally (no pattern:
# "swarm/vehicle_1/command" matches neither vehicle 12's nor any other).
for id in "${IDS[@]}"; do
  make_identity "agent_$id"
  {
    rule publish "$(command_topic "$id")" "$T_STATUS"
    rule subscribe "$(view_topic "$id")" "$T_INFO" "${MISSION[@]}"
  } | write_permissions "agent_$id"
done
for ((i = 1; i <= PROBES; i++)); do
  make_identity "probe_$i"
  { rule publish "probe/*"; rule subscribe "probe/*"; } | write_permissions "probe_$i"
done
rm -f "$CA/identity_ca.srl"
# The folders to their processes' user: each holds one participant's key
# (mode 600), which that user alone must read. ca/ stays the caller's.
if [ -n "$OWNER" ]; then
  for d in "$DIR"/*/; do
    d="${d%/}"
    if [ "$d" = "$CA" ] || [ ! -f "$d/key.pem" ]; then continue; fi
    chown -R "$OWNER_UID:$OWNER_GID" "$d" || die "cannot give $d to $OWNER_UID:$OWNER_GID"
    chmod 700 "$d"; chmod 600 "$d/key.pem"
  done
  echo "make_pki: every participant folder now belongs to $OWNER_UID:$OWNER_GID (folders 700, key.pem 600)"
fi
echo "make_pki: $DIR ready ($LEVEL; sim_world ground_station observer ${IDS[*]/#/agent_}); hand each process its own folder only"

#!/bin/sh
# Container entrypoint (deploy/container/entrypoint.sh): runs one of the programs with the given arguments.
# A scenario given by bare name (paper_delta.yaml) is taken from the image's
# /opt/quadswarm/scenarios when no such file is in the working directory.
# SWARM_TRANSPORT defaults to lan in the image (UDP only, no /dev/shm needed).
set -e
usage() {
  cat <<'TXT'
usage: docker run IMAGE PROGRAM [ARGS...]   (the image's entrypoint.sh)

  sim_world SCENARIO [options]        the simulator (sim_world --help)
  agent SCENARIO --ids N [options]    one agent process (agent --help)
  ground_station COMMAND [options]    recorder / mission injection (ground_station --help)
  discovery-server [-i ID -l IP -p PORT]   a Fast DDS Discovery Server (default -i 0 -l 0.0.0.0 -p 11811)
  scenarios                           list the scenarios in the image
TXT
}
[ $# -ge 1 ] || { usage; exit 2; }
program="$1"; shift
case "$program" in
  sim_world|agent|ground_station) ;;
  discovery-server|discovery_server)
    [ $# -gt 0 ] || set -- -i 0 -l 0.0.0.0 -p 11811
    exec /opt/quadswarm/bin/fast-discovery-server "$@";;
  scenarios) ls /opt/quadswarm/scenarios; exit 0;;
  -h|--help|help) usage; exit 0;;
  *) echo "entrypoint: unknown program '$program'" >&2; usage >&2; exit 2;;
esac
# Resolve bare scenario names.
n=$#
while [ "$n" -gt 0 ]; do
  a="$1"; shift; n=$((n - 1))
  case "$a" in
    *.yaml|*.yml) [ -e "$a" ] || [ ! -e "/opt/quadswarm/scenarios/$a" ] || a="/opt/quadswarm/scenarios/$a";;
  esac
  set -- "$@" "$a"
done
exec "/opt/quadswarm/bin/$program" "$@"

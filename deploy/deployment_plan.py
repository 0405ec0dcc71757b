#!/usr/bin/env python3
"""Reads a deployment file (which host runs which quadswarm processes) and
prints either the plan for every host (--print-plan) or, for one host, the
processes to start as shell-quoted lines for deploy/run_host.sh.

Deployment file (YAML; deploy/deployments/*.yaml are examples):

    domain: 0                       # DDS domain id, 0..232 (optional; --domain overrides)
    discovery: multicast            # multicast | peers | server
    discovery_server: 10.0.0.1:11811   # discovery: server (the host with role discovery_server listens there)
    hosts:
      ground:                       # a host name: what --host takes
        address: 10.0.0.1           # its IPv4 address (peers discovery, messages)
        run: [discovery_server, sim_world, ground_station]
      uav-a:
        address: 10.0.0.2
        agents: 1-2                 # vehicle ids: "1-2", "1,3", [1, 2] or 3
        agents_per_process: 2       # optional, default 1
        peers: [10.0.0.1]           # optional, this host's own extra unicast peers

discovery: peers without a global peers list announces to the hosts that run
sim_world or ground_station (every process talks to those only).

Usage: deployment_plan.py FILE SCENARIO --print-plan
       deployment_plan.py FILE SCENARIO --host NAME
Exit 2 with one line naming the problem if the file is invalid.
"""
import re
import shlex
import sys

try:
    import yaml
except ImportError:
    print("deployment: python3-yaml is not installed (apt-get install python3-yaml)", file=sys.stderr)
    sys.exit(2)

ROLES = ("sim_world", "ground_station", "discovery_server")


def die(msg):
    print(f"deployment: {msg}", file=sys.stderr)
    sys.exit(2)


def scenario_ids(path):
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
        return [int(v["id"]) for v in doc["vehicles"]]
    except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError) as e:
        die(f"cannot read vehicle ids from scenario {path}: {e}")


def parse_ids(value, where):
    items = value if isinstance(value, list) else [value]
    ids = []
    for item in items:
        for part in str(item).split(","):
            part = part.strip()
            m = re.fullmatch(r"(\d+)\s*-\s*(\d+)", part)
            if m:
                a, b = int(m.group(1)), int(m.group(2))
                if b < a:
                    die(f"{where}: range {part} is backwards")
                ids.extend(range(a, b + 1))
            elif re.fullmatch(r"\d+", part):
                ids.append(int(part))
            else:
                die(f"{where}: '{part}' is not a vehicle id or range like 1-3")
    return ids


def ipv4(text, where):
    if not isinstance(text, str) or not re.fullmatch(r"(\d{1,3})(\.\d{1,3}){3}", text) or any(
            int(x) > 255 for x in text.split(".")):
        die(f"{where}: '{text}' is not an IPv4 address")
    return text


def load(path, scenario):
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        die(f"cannot open {path}: {e.strerror}")
    except yaml.YAMLError as e:
        die(f"{path} is not valid YAML: {e}")
    if not isinstance(doc, dict) or not isinstance(doc.get("hosts"), dict) or not doc["hosts"]:
        die(f"{path}: needs a 'hosts:' mapping of host name -> what it runs")
    for key in doc:
        if key not in ("domain", "discovery", "discovery_server", "hosts", "peers"):
            die(f"{path}: unknown key '{key}' (domain, discovery, discovery_server, peers, hosts)")
    discovery = doc.get("discovery", "multicast")
    if discovery not in ("multicast", "peers", "server"):
        die(f"{path}: discovery must be multicast, peers or server, not '{discovery}'")
    domain = doc.get("domain", 0)
    if not isinstance(domain, int) or not 0 <= domain <= 232:
        die(f"{path}: domain must be 0..232")
    server = doc.get("discovery_server")
    if discovery == "server":
        if not isinstance(server, str) or not re.fullmatch(r"[^:\s]+:\d{1,5}", server):
            die(f"{path}: discovery: server needs discovery_server: ADDRESS:PORT")
    hosts = {}
    wanted = scenario_ids(scenario)
    owner = {}
    for name, spec in doc["hosts"].items():
        where = f"{path}: hosts.{name}"
        if not re.fullmatch(r"[A-Za-z0-9_.-]+", str(name)):
            die(f"{where}: host names are letters, digits, '-', '_', '.'")
        spec = spec or {}
        if not isinstance(spec, dict):
            die(f"{where}: must be a mapping (address, run, agents, agents_per_process, peers)")
        for key in spec:
            if key not in ("address", "run", "agents", "agents_per_process", "peers"):
                die(f"{where}: unknown key '{key}' (address, run, agents, agents_per_process, peers)")
        if "address" not in spec:
            die(f"{where}: needs address: (its IPv4 address)")
        run = spec.get("run", [])
        run = run if isinstance(run, list) else [run]
        for role in run:
            if role not in ROLES:
                die(f"{where}.run: unknown role '{role}' ({', '.join(ROLES)}; agents go in agents:)")
        ids = parse_ids(spec["agents"], f"{where}.agents") if "agents" in spec else []
        for i in ids:
            if i not in wanted:
                die(f"{where}.agents: vehicle {i} is not in the scenario (ids {','.join(map(str, wanted))})")
            if i in owner:
                die(f"{where}.agents: vehicle {i} is also on host {owner[i]}")
            owner[i] = name
        per = spec.get("agents_per_process", 1)
        if not isinstance(per, int) or per < 1:
            die(f"{where}.agents_per_process must be a whole number >= 1")
        groups = [ids[k:k + per] for k in range(0, len(ids), per)]
        peers = [ipv4(p, f"{where}.peers") for p in (spec.get("peers") or [])]
        hosts[str(name)] = {"address": ipv4(spec["address"], f"{where}.address"), "run": run,
                            "groups": groups, "peers": peers}
    for role in ("sim_world", "ground_station"):
        on = [h for h, s in hosts.items() if role in s["run"]]
        if len(on) != 1:
            die(f"{path}: exactly one host must run {role} (found {len(on)}: {', '.join(on) or 'none'})")
    ds_hosts = [h for h, s in hosts.items() if "discovery_server" in s["run"]]
    if discovery == "server" and not ds_hosts:
        print(f"deployment: note: no host runs discovery_server; {server} must be started by other means",
              file=sys.stderr)
    if discovery != "server" and ds_hosts:
        die(f"{path}: host {ds_hosts[0]} runs discovery_server but discovery is {discovery}")
    missing = [i for i in wanted if i not in owner]
    if missing:
        die(f"{path}: vehicles {','.join(map(str, missing))} of the scenario are on no host")
    global_peers = [ipv4(p, f"{path}: peers") for p in (doc.get("peers") or [])]
    if discovery == "peers" and not global_peers:
        # Agents announce themselves to the hubs' participant ids only
        # (dds/participant.hpp DiscoveryRole): the simulator's and the
        # ground station's hosts are all they need to know.
        global_peers = [s["address"] for s in hosts.values() if "sim_world" in s["run"] or "ground_station" in s["run"]]
    return {"domain": domain, "discovery": discovery, "server": server, "hosts": hosts, "peers": global_peers}


def transport_args(plan, host):
    args = ["--transport", "lan"]
    peers = plan["peers"] + [p for p in plan["hosts"][host]["peers"] if p not in plan["peers"]]
    if peers:
        args += ["--peers", ",".join(peers)]
    if plan["discovery"] == "server":
        args += ["--discovery-server", plan["server"]]
    return args


def main(argv):
    if argv[:1] in (["-h"], ["--help"]):
        print(__doc__.strip())
        return
    if not ((len(argv) == 3 and argv[2] == "--print-plan") or (len(argv) == 4 and argv[2] == "--host")):
        print("usage: " + __doc__.split("Usage: ")[1].split("Exit 2")[0].strip(), file=sys.stderr)
        sys.exit(2)
    path, scenario = argv[0], argv[1]
    plan = load(path, scenario)
    procs = sum(len(s["groups"]) for s in plan["hosts"].values())
    where = {role: next(h for h, s in plan["hosts"].items() if role in s["run"]) for role in ("sim_world", "ground_station")}
    if argv[2] == "--print-plan":
        print(f"deployment {path}: scenario {scenario}, domain {plan['domain']}, discovery {plan['discovery']}"
              + (f" via {plan['server']}" if plan["discovery"] == "server" else "")
              + (f", peers {','.join(plan['peers'])}" if plan["peers"] else ""))
        print(f"{'host':<16} {'address':<16} processes")
        for name, s in plan["hosts"].items():
            items = [r if r != "discovery_server" else f"discovery_server({plan['server']})" for r in s["run"]]
            items = [i for i in items if i.startswith("discovery")] + [i for i in items if not i.startswith("discovery")]
            items += ["agent[" + ",".join(map(str, g)) + "]" for g in s["groups"]]
            print(f"{name:<16} {s['address']:<16} {' '.join(items) or '-'}")
        print(f"{procs} agent process(es); sim_world waits for them and for the recorder on {where['ground_station']}.")
        print(f"On every host: deploy/run_swarm.sh {scenario} --deployment {path} --host NAME")
        return
    host = argv[3]
    if host not in plan["hosts"]:
        die(f"host '{host}' is not in {path} (hosts: {', '.join(plan['hosts'])})")
    s = plan["hosts"][host]
    q = lambda *xs: " ".join(shlex.quote(str(x)) for x in xs)
    print(q("domain", plan["domain"]))
    print(q("transport", *transport_args(plan, host)))
    print(q("agent_processes", procs))
    print(q("sim_world_host", where["sim_world"], plan["hosts"][where["sim_world"]]["address"]))
    print(q("ground_station_host", where["ground_station"], plan["hosts"][where["ground_station"]]["address"]))
    for name, other in plan["hosts"].items():
        for g in other["groups"]:
            for i in g:
                print(q("vehicle_host", i, name, other["address"]))
    if "discovery_server" in s["run"]:
        print(q("discovery_server", plan["server"]))
    if "sim_world" in s["run"]:
        print(q("sim_world"))
    for g in s["groups"]:
        print(q("agent", ",".join(map(str, g))))
    if "ground_station" in s["run"]:
        print(q("ground_station"))


if __name__ == "__main__":
    main(sys.argv[1:])

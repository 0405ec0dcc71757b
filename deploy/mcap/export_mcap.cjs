// Writes RUN_DIR/run.mcap from a run directory's CSV files (docs/run_directory.md):
// ROS 2 messages of ros2/swarm_msgs (schema encoding ros2msg, message encoding
// cdr) that ROS 2 tools and Foxglove read natively, plus a JSON channel of the
// formation errors and the run's summary.json and scenario.yaml as
// attachments. Log and publish times are simulated time (ns).
//   node export_mcap.cjs RUN_DIR OUT.mcap MSG_DIR IDL
// Needs @mcap/core on NODE_PATH (deploy/setup_mcap.sh).
"use strict";
const fs = require("fs");
const path = require("path");
const { McapWriter } = require("@mcap/core");
const { Package } = require("./ros2msg_cdr.cjs");

// Topics as ROS 2 names them: idl/swarm.idl's names with a leading /
// (`const string kTopicGoal = "swarm/mission/goal";`).
function idlTopics(idlFile) {
  const text = fs.readFileSync(idlFile, "utf8");
  const topic = (name) => {
    const m = text.match(new RegExp(`^const string ${name} = "([^"]+)";`, "m"));
    if (!m) throw new Error(`${idlFile}: no ${name}`);
    return `/${m[1]}`;
  };
  // Commands: one topic per vehicle (kTopicVehiclePrefix + id + kTopicCommandSuffix).
  const prefix = topic("kTopicVehiclePrefix"), suffix = topic("kTopicCommandSuffix").slice(1);
  return {
    state: topic("kTopicSwarmState"), command: (id) => `${prefix}${id}${suffix}`,
    isCommand: (t) => t.startsWith(prefix) && t.endsWith(suffix), status: topic("kTopicAgentStatus"),
    event: topic("kTopicWorldEvent"), goal: topic("kTopicGoal"), obstacles: topic("kTopicObstacles"),
    formation: topic("kTopicFormation"),
    errors: "/swarm/formation_errors",  // errors.csv: the recorder's, no DDS topic
  };
}
const TOPICS = idlTopics(process.argv[5] || path.join(__dirname, "../../idl/swarm.idl"));
const MODES = { waiting: 0, active: 1, failsafe: 2 };  // VehicleState.msg
const EVENTS = {  // WorldEvent.msg, the kind column of events.csv
  collision_vehicles: 0, collision_obstacle: 1, failsafe_enter: 2, failsafe_exit: 3,
  agent_lost: 4, agent_joined: 5, out_of_bounds: 6, ground_impact: 7,
};

// A CSV file of the recorder: header and rows as objects of strings.
function readCsv(file) {
  if (!fs.existsSync(file)) return [];
  const lines = fs.readFileSync(file, "utf8").split("\n").filter((l) => l.length > 0);
  if (lines.length === 0) return [];
  const header = lines[0].split(",");
  return lines.slice(1).map((line) => {
    const cells = line.split(",");
    const row = {};
    header.forEach((h, i) => { row[h] = cells[i] === undefined ? "" : cells[i]; });
    return row;
  });
}
const num = (s) => (s === "" || s === undefined ? NaN : Number(s));  // empty cell: not finite
const int = (s) => (s === "" || s === undefined ? 0 : Number(s));
const ns = (t) => BigInt(Math.round(t * 1e9));

// Every message, built from the CSV files, in time order.
function buildMessages(runDir, clock) {
  const out = [];
  const add = (topic, t, value) => out.push({ topic, t, value, order: out.length });

  // mission.csv: a revision change is one row per item (one per obstacle).
  const mission = readCsv(path.join(runDir, "mission.csv"));
  const revisions = [];  // [t, kind, revision] to stamp the states
  for (let i = 0; i < mission.length; ++i) {
    const r = mission[i];
    const t = num(r.t);
    if (r.item === "goal") {
      const active = r.goal_x !== "";
      add(TOPICS.goal, t, { revision: int(r.revision), x: active ? num(r.goal_x) : 0, y: active ? num(r.goal_y) : 0, active });
      revisions.push([t, "goal_revision", int(r.revision)]);
    } else if (r.item === "formation") {
      add(TOPICS.formation, t, { revision: int(r.revision), name: r.formation, leader_id: int(r.leader) });
      revisions.push([t, "formation_revision", int(r.revision)]);
    } else if (r.item === "obstacles" || r.item === "obstacle") {
      const set = { revision: int(r.revision), obstacles: [] };
      while (i < mission.length && mission[i].t === r.t && mission[i].revision === r.revision &&
             (mission[i].item === "obstacle" || mission[i].item === "obstacles")) {
        const o = mission[i++];
        if (o.item === "obstacle")
          set.obstacles.push({ obstacle_id: int(o.obstacle_id), x: num(o.obstacle_x), y: num(o.obstacle_y), radius: num(o.obstacle_radius) });
      }
      --i;
      add(TOPICS.obstacles, t, set);
      revisions.push([t, "obstacles_revision", int(r.revision)]);
    }
  }

  // states.csv: one row per vehicle per state; a SwarmState per time.
  const states = readCsv(path.join(runDir, "states.csv"));
  const current = { formation_revision: 0, goal_revision: 0, obstacles_revision: 0 };
  let next_revision = 0, tick = 0;
  for (let i = 0; i < states.length;) {
    const t = num(states[i].t);
    while (next_revision < revisions.length && revisions[next_revision][0] <= t) {
      current[revisions[next_revision][1]] = revisions[next_revision][2];
      ++next_revision;
    }
    const vehicles = [];
    for (; i < states.length && num(states[i].t) === t; ++i) {
      const s = states[i];
      vehicles.push({
        vehicle_id: int(s.id),
        position: { x: num(s.x), y: num(s.y), z: num(s.z) },
        velocity: { x: num(s.vx), y: num(s.vy), z: num(s.vz) },
        euler: { x: num(s.phi), y: num(s.theta), z: num(s.psi) },
        euler_rates: { x: 0, y: 0, z: 0 },  // not in states.csv
        mode: MODES[s.mode] === undefined ? 0 : MODES[s.mode],
      });
    }
    add(TOPICS.state, t, { tick: tick++, sim_time: t, lockstep: clock === "lockstep", ...current, vehicles });
  }

  // status.csv: each status also carries the command that cycle sent.
  for (const s of readCsv(path.join(runDir, "status.csv"))) {
    const t = num(s.t), id = int(s.id);
    const inputs = { thrust: num(s.thrust), tau_theta: num(s.tau_theta), tau_phi: num(s.tau_phi), tau_psi: num(s.tau_psi) };
    add(TOPICS.status, t, {
      vehicle_id: id, sim_time: t, force: { x: num(s.fx), y: num(s.fy), z: 0 }, ...inputs,
      loop_period: num(s.loop_period), overruns: int(s.overruns), state_age: num(s.state_age),
      neighbours_lost: int(s.neighbours_lost), failsafe_hold: s.failsafe_hold === "1",
    });
    add(TOPICS.command(id), t, { vehicle_id: id, ...inputs });
  }

  for (const e of readCsv(path.join(runDir, "events.csv"))) {
    const t = num(e.t);
    add(TOPICS.event, t, { kind: EVENTS[e.kind] === undefined ? 0 : EVENTS[e.kind], sim_time: t, vehicle_id: int(e.vehicle),
                           other_id: int(e.other), distance: num(e.distance) });
  }

  for (const e of readCsv(path.join(runDir, "errors.csv"))) {
    const value = {};
    for (const [k, v] of Object.entries(e)) value[k] = v === "" ? null : Number(v);
    add(TOPICS.errors, num(e.t), value);
  }
  out.sort((a, b) => a.t - b.t || a.order - b.order);
  return out;
}

const SCHEMAS = {
  [TOPICS.state]: "SwarmState", [TOPICS.status]: "AgentStatus",
  [TOPICS.event]: "WorldEvent", [TOPICS.goal]: "Goal", [TOPICS.obstacles]: "ObstacleSet", [TOPICS.formation]: "Formation",
};
// The per-vehicle command topics of the run, added as they appear.
const schemaOf = (topic) => SCHEMAS[topic] || (TOPICS.isCommand(topic) ? "ControlCommand" : undefined);

async function main() {
  const [runDir, outFile, msgDir] = process.argv.slice(2);
  if (!runDir || !outFile || !msgDir) throw new Error("usage: export_mcap.cjs RUN_DIR OUT.mcap MSG_DIR IDL");
  let summary = {};
  const summaryFile = ["summary.json", "summary.partial.json"].map((f) => path.join(runDir, f)).find((f) => fs.existsSync(f));
  if (summaryFile) summary = JSON.parse(fs.readFileSync(summaryFile, "utf8"));
  const messages = buildMessages(runDir, summary.clock);
  const pkg = new Package(msgDir, "swarm_msgs");

  const fd = fs.openSync(outFile + ".tmp", "w");
  let position = 0n;
  const writable = {
    write: async (buffer) => { fs.writeSync(fd, buffer); position += BigInt(buffer.byteLength); },
    position: () => position,
  };
  const writer = new McapWriter({ writable, chunkSize: 4 * 1024 * 1024 });
  await writer.start({ profile: "ros2", library: "quadswarm deploy/export_mcap.sh" });
  const channels = {}, schemaIds = {};
  const commandTopics = [...new Set(messages.map((m) => m.topic).filter((t) => !SCHEMAS[t] && t !== TOPICS.errors))].sort();
  for (const topic of [...Object.keys(SCHEMAS), ...commandTopics]) {
    const type = schemaOf(topic);
    if (schemaIds[type] === undefined) schemaIds[type] = await writer.registerSchema(pkg.schema(type));
    channels[topic] = await writer.registerChannel({ schemaId: schemaIds[type], topic, messageEncoding: "cdr", metadata: new Map() });
  }
  const errorsSchema = await writer.registerSchema({
    name: "quadswarm.FormationErrors", encoding: "jsonschema",
    data: new TextEncoder().encode(JSON.stringify({
      type: "object", description: "a row of errors.csv (docs/run_directory.md): m, t in s; null: not finite",
      additionalProperties: { type: ["number", "null"] } })),
  });
  channels[TOPICS.errors] = await writer.registerChannel({ schemaId: errorsSchema, topic: TOPICS.errors, messageEncoding: "json", metadata: new Map() });

  const sequence = {};
  for (const m of messages) {
    const data = m.topic === TOPICS.errors ? new TextEncoder().encode(JSON.stringify(m.value)) : pkg.encode(schemaOf(m.topic), m.value);
    sequence[m.topic] = (sequence[m.topic] || 0) + 1;
    const time = ns(m.t);
    await writer.addMessage({ channelId: channels[m.topic], sequence: sequence[m.topic], logTime: time, publishTime: time, data });
  }
  for (const [name, mediaType] of [["summary.json", "application/json"], ["scenario.yaml", "application/yaml"], ["sim_stats.json", "application/json"]]) {
    const file = path.join(runDir, name);
    if (!fs.existsSync(file)) continue;
    await writer.addAttachment({ name, mediaType, logTime: 0n, createTime: 0n, data: fs.readFileSync(file) });
  }
  const p = summary.provenance || {};
  await writer.addMetadata({ name: "quadswarm", metadata: new Map([
    ["scenario", String(summary.scenario || "")], ["clock", String(summary.clock || "")],
    ["commit", String(p.commit || "unknown")], ["contract_version", String(p.contract_version || "")],
    ["time", "simulated seconds (log time 0 = the start of the run)"]]) });
  await writer.end();
  fs.closeSync(fd);
  fs.renameSync(outFile + ".tmp", outFile);
  const counts = Object.entries(sequence).map(([t, n]) => `${t} ${n}`).join(", ");
  console.log(`export_mcap: wrote ${outFile} (${messages.length} messages: ${counts})`);
}

main().catch((e) => { console.error(`export_mcap: ${e.message}`); process.exit(1); });

// Reads a run.mcap back with @mcap/core's indexed reader, decodes every ROS 2
// message with Foxglove's own .msg parser and CDR reader (@foxglove/rosmsg,
// @foxglove/rosmsg2-serialization: what Foxglove does with the file), and
// compares message counts and values with the run directory's CSV files.
//   node check_mcap.cjs RUN_DIR RUN.mcap     (exit 0: all match; 1: the differences)
"use strict";
const fs = require("fs");
const path = require("path");
const { McapIndexedReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

const [runDir, mcapFile] = process.argv.slice(2);
const problems = [];
const expect = (ok, what) => { if (!ok && problems.length < 50) problems.push(what); };

function csv(name) {
  const file = path.join(runDir, name);
  if (!fs.existsSync(file)) return [];
  const [head, ...lines] = fs.readFileSync(file, "utf8").trim().split("\n");
  const keys = head.split(",");
  return lines.filter((l) => l).map((l) => { const c = l.split(","); return Object.fromEntries(keys.map((k, i) => [k, c[i] ?? ""])); });
}
// A CSV cell and a decoded double: the same number, or empty and not finite.
const same = (cell, value) => (cell === "" ? !Number.isFinite(value) : Number(cell) === value);
const sameInt = (cell, value) => Number(cell === "" ? 0 : cell) === Number(value);
const show = (v) => JSON.stringify(v, (k, x) => (typeof x === "bigint" ? Number(x) : x));

async function main() {
  const fd = await fs.promises.open(mcapFile, "r");
  const size = (await fd.stat()).size;
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      await fd.read(buffer, 0, Number(length), Number(offset));
      return buffer;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const byTopic = {};
  const decoders = new Map(), constants = {};
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    const text = new TextDecoder().decode(schema.data);
    if (channel.messageEncoding === "cdr") {
      expect(schema.encoding === "ros2msg", `${channel.topic}: schema encoding ${schema.encoding}, not ros2msg`);
      expect(/^swarm_msgs\/msg\/[A-Za-z]+$/.test(schema.name), `${channel.topic}: schema name ${schema.name}`);
      const definitions = parse(text, { ros2: true });
      decoders.set(id, new MessageReader(definitions));
      for (const definition of definitions)
        for (const field of definition.definitions) if (field.isConstant) constants[field.name] = Number(field.value);
    } else {
      expect(channel.messageEncoding === "json", `${channel.topic}: message encoding ${channel.messageEncoding}`);
      decoders.set(id, { readMessage: (data) => JSON.parse(new TextDecoder().decode(data)) });
    }
    byTopic[channel.topic] = [];
  }
  let total = 0;
  for await (const m of reader.readMessages()) {
    const topic = reader.channelsById.get(m.channelId).topic;
    byTopic[topic].push({ logTime: m.logTime, value: decoders.get(m.channelId).readMessage(m.data) });
    ++total;
  }
  await fd.close();
  const stamp = (t) => BigInt(Math.round(Number(t) * 1e9));
  const topic = (name, count) => {
    const got = byTopic[name] || [];
    expect(got.length === count, `${name}: ${got.length} messages, the CSV files give ${count}`);
    return got;
  };

  // states.csv: one SwarmState per time, its vehicles in the rows' order.
  const rows = csv("states.csv");
  const times = [...new Set(rows.map((r) => r.t))];
  const states = topic("/swarm/state", times.length);
  let row = 0;
  states.forEach((s, k) => {
    expect(s.logTime === stamp(times[k]), `state ${k}: log time ${s.logTime}, t ${times[k]}`);
    expect(same(times[k], s.value.sim_time), `state ${k}: sim_time ${s.value.sim_time}, t ${times[k]}`);
    for (const v of s.value.vehicles) {
      const r = rows[row++] || {};
      const where = `state t=${r.t} vehicle ${r.id}`;
      expect(sameInt(r.id, v.vehicle_id), `${where}: vehicle_id ${v.vehicle_id}`);
      for (const [cell, value] of [["x", v.position.x], ["y", v.position.y], ["z", v.position.z], ["vx", v.velocity.x],
                                   ["vy", v.velocity.y], ["vz", v.velocity.z], ["phi", v.euler.x], ["theta", v.euler.y],
                                   ["psi", v.euler.z]])
        expect(same(r[cell], value), `${where}: ${cell} ${r[cell]} decoded as ${value}`);
      expect(v.mode === constants[`VEHICLE_${String(r.mode).toUpperCase()}`], `${where}: mode ${r.mode} decoded as ${v.mode}`);
    }
  });
  expect(row === rows.length, `states: ${row} vehicle samples decoded, states.csv has ${rows.length}`);

  // status.csv: an AgentStatus and a ControlCommand per row. The rows are
  // in arrival order (agents answer in any order), the messages in time
  // order: matched by time and vehicle.
  const status = csv("status.csv");
  // Commands: one topic per vehicle (/swarm/vehicle_<id>/command), as on the wire.
  const commandTopics = Object.keys(byTopic).filter((t) => /^\/swarm\/vehicle_\d+\/command$/.test(t));
  const commands = commandTopics.flatMap((t) => byTopic[t].map((x) => ({ ...x, topic: t })));
  expect(commands.length === status.length, `commands: ${commands.length} messages on ${commandTopics.length} topics, status.csv gives ${status.length}`);
  for (const x of commands)
    expect(x.topic === `/swarm/vehicle_${x.value.vehicle_id}/command`, `${x.topic}: a command of vehicle ${x.value.vehicle_id}`);
  const statuses = topic("/swarm/agent_status", status.length);
  const byKey = (list, id) => {
    const m = new Map();
    for (const x of list) {
      const key = `${x.logTime}/${id(x.value)}`;
      if (!m.has(key)) m.set(key, []);
      m.get(key).push(x);
    }
    return m;
  };
  const statusByKey = byKey(statuses, (v) => v.vehicle_id), commandByKey = byKey(commands, (v) => v.vehicle_id);
  status.forEach((r) => {
    const key = `${stamp(r.t)}/${Number(r.id)}`;
    const sm = (statusByKey.get(key) || []).shift(), cm = (commandByKey.get(key) || []).shift();
    expect(sm && cm, `status t=${r.t} vehicle ${r.id}: no message at that time for that vehicle`);
    const s = (sm || {}).value || {}, c = (cm || {}).value || {};
    const where = `status t=${r.t} vehicle ${r.id}`;
    expect(sameInt(r.id, s.vehicle_id) && sameInt(r.id, c.vehicle_id), `${where}: vehicle ids ${s.vehicle_id} ${c.vehicle_id}`);
    expect(same(r.t, s.sim_time), `${where}: sim_time ${s.sim_time}`);
    expect(same(r.fx, s.force.x) && same(r.fy, s.force.y), `${where}: force ${s.force.x} ${s.force.y}`);
    for (const k2 of ["thrust", "tau_theta", "tau_phi", "tau_psi"])
      expect(same(r[k2], s[k2]) && same(r[k2], c[k2]), `${where}: ${k2} ${r[k2]} decoded as ${s[k2]} / ${c[k2]}`);
    for (const k2 of ["loop_period", "state_age"]) expect(same(r[k2], s[k2]), `${where}: ${k2} ${r[k2]} decoded as ${s[k2]}`);
    for (const k2 of ["overruns", "neighbours_lost"]) expect(sameInt(r[k2], s[k2]), `${where}: ${k2} ${r[k2]} decoded as ${s[k2]}`);
    expect((r.failsafe_hold === "1") === s.failsafe_hold, `${where}: failsafe_hold ${r.failsafe_hold} decoded as ${s.failsafe_hold}`);
  });

  const events = csv("events.csv");
  topic("/swarm/world_event", events.length).forEach((e, k) => {
    const r = events[k], v = e.value;
    expect(v.kind === constants[`EVENT_${r.kind.toUpperCase()}`], `event ${k}: kind ${r.kind} decoded as ${v.kind}`);
    expect(same(r.t, v.sim_time) && sameInt(r.vehicle, v.vehicle_id) && sameInt(r.other, v.other_id) && same(r.distance, v.distance),
           `event ${k}: ${show(v)} vs ${show(r)}`);
  });

  // mission.csv: a goal or formation row is one revision; obstacle rows of
  // one time and revision are one ObstacleSet ("obstacles": the empty set).
  const mission = csv("mission.csv");
  const goals = mission.filter((r) => r.item === "goal");
  topic("/swarm/mission/goal", goals.length).forEach((g, k) => {
    const r = goals[k], v = g.value;
    expect(sameInt(r.revision, v.revision) && v.active === (r.goal_x !== ""), `goal ${k}: ${show(v)}`);
    if (v.active) expect(same(r.goal_x, v.x) && same(r.goal_y, v.y), `goal ${k}: ${v.x}, ${v.y} vs ${r.goal_x}, ${r.goal_y}`);
  });
  const formations = mission.filter((r) => r.item === "formation");
  topic("/swarm/mission/formation", formations.length).forEach((f, k) => {
    expect(f.value.name === formations[k].formation && sameInt(formations[k].leader, f.value.leader_id) &&
           sameInt(formations[k].revision, f.value.revision), `formation ${k}: ${show(f.value)}`);
  });
  const sets = new Map();
  for (const r of mission.filter((r) => r.item === "obstacle" || r.item === "obstacles")) {
    const key = `${r.t}/${r.revision}`;
    if (!sets.has(key)) sets.set(key, []);
    if (r.item === "obstacle") sets.get(key).push(r);
  }
  const expected = [...sets.values()];
  topic("/swarm/mission/obstacles", expected.length).forEach((o, k) => {
    const want = expected[k];
    expect(o.value.obstacles.length === want.length, `obstacle set ${k}: ${o.value.obstacles.length} obstacles, ${want.length} rows`);
    o.value.obstacles.forEach((ob, j) => {
      const r = want[j] || {};
      expect(sameInt(r.obstacle_id, ob.obstacle_id) && same(r.obstacle_x, ob.x) && same(r.obstacle_y, ob.y) &&
             same(r.obstacle_radius, ob.radius), `obstacle set ${k} #${j}: ${show(ob)}`);
    });
  });

  const errors = csv("errors.csv");
  topic("/swarm/formation_errors", errors.length).forEach((e, k) => {
    for (const [key, cell] of Object.entries(errors[k]))
      expect(cell === "" ? e.value[key] === null : Number(cell) === e.value[key], `errors t=${errors[k].t}: ${key} ${cell} vs ${e.value[key]}`);
  });

  if (problems.length) {
    console.error(`check_mcap: ${mcapFile} does not match ${runDir}:\n  ${problems.join("\n  ")}`);
    process.exit(1);
  }
  const counts = Object.entries(byTopic).map(([t, m]) => `${t} ${m.length}`).join(", ");
  console.log(`check_mcap: ${total} messages match the CSV files (${counts})`);
}

main().catch((e) => { console.error(`check_mcap: ${e.stack}`); process.exit(1); });

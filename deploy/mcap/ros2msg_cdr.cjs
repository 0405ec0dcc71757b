// ROS 2 .msg definitions (ros2/swarm_msgs/msg) as MCAP `ros2msg` schemas, and
// messages encoded as ROS 2 puts them on the wire: CDR, little-endian XCDR1,
// a 4-byte encapsulation header (0x00 0x01 0x00 0x00), then every primitive
// aligned to its size (8 at most) counted from the end of that header;
// strings are a uint32 length with the terminating NUL, then the bytes and
// the NUL; sequences a uint32 count, then the elements. Only what the
// swarm_msgs files use: bool, uint32, uint64, int64, float64, bounded strings,
// nested messages of the package and bounded or unbounded sequences.
"use strict";
const fs = require("fs");
const path = require("path");

const PRIMITIVES = {
  bool: { size: 1, write: (v, o, x) => v.setUint8(o, x ? 1 : 0) },
  uint32: { size: 4, write: (v, o, x) => v.setUint32(o, x, true) },
  uint64: { size: 8, write: (v, o, x) => v.setBigUint64(o, BigInt(x), true) },
  int64: { size: 8, write: (v, o, x) => v.setBigInt64(o, BigInt(x), true) },
  float64: { size: 8, write: (v, o, x) => v.setFloat64(o, x, true) },
};

// One .msg file: its fields in order (constants are part of the schema text
// only: they are not on the wire).
function parseMsg(text, file) {
  const fields = [];
  for (const raw of text.split("\n")) {
    const line = raw.replace(/#.*/, "").trim();
    if (!line) continue;
    const m = line.match(/^([A-Za-z0-9_/]+)(<=\d+)?(\[(<=)?(\d*)\])?\s+([A-Za-z0-9_]+)\s*(=.*)?$/);
    if (!m) throw new Error(`${file}: cannot read '${raw}'`);
    if (m[7] !== undefined) continue;  // a constant
    if (m[3] && m[5] && !m[4]) throw new Error(`${file}: fixed-size arrays are not supported ('${raw}')`);
    fields.push({ type: m[1], name: m[6], sequence: Boolean(m[3]) });
  }
  return fields;
}

class Package {
  // dir: ros2/swarm_msgs/msg; package: swarm_msgs.
  constructor(dir, pkg) {
    this.dir = dir;
    this.pkg = pkg;
    this.types = new Map();  // name -> {text, fields}
  }
  type(name) {
    if (!this.types.has(name)) {
      const file = path.join(this.dir, `${name}.msg`);
      const text = fs.readFileSync(file, "utf8");
      this.types.set(name, { text, fields: parseMsg(text, file) });
    }
    return this.types.get(name);
  }
  // The message's nested types, each once, in order of first use.
  dependencies(name, seen = new Set()) {
    const out = [];
    for (const f of this.type(name).fields) {
      if (PRIMITIVES[f.type] || f.type === "string" || seen.has(f.type)) continue;
      seen.add(f.type);
      out.push(f.type, ...this.dependencies(f.type, seen));
    }
    return out;
  }
  // The MCAP `ros2msg` schema: the message's .msg text, then each dependency
  // after a line of 80 '=' and "MSG: swarm_msgs/<Name>" (the concatenation
  // rosbag2 writes and the MCAP format registry describes).
  schema(name) {
    let text = this.type(name).text.trimEnd() + "\n";
    for (const dep of this.dependencies(name))
      text += `${"=".repeat(80)}\nMSG: ${this.pkg}/${dep}\n${this.type(dep).text.trimEnd()}\n`;
    return { name: `${this.pkg}/msg/${name}`, encoding: "ros2msg", data: new TextEncoder().encode(text) };
  }
  // CDR bytes of `value` (an object with the .msg field names; a missing
  // number is 0, a missing sequence empty, a missing string "").
  encode(name, value) {
    const w = new CdrWriter();
    this.write(w, name, value);
    return w.bytes();
  }
  write(w, name, value) {
    for (const f of this.type(name).fields) {
      const x = value === undefined ? undefined : value[f.name];
      if (f.sequence) {
        const items = x || [];
        w.uint32(items.length);
        for (const item of items) this.writeOne(w, f.type, item);
      } else {
        this.writeOne(w, f.type, x);
      }
    }
  }
  writeOne(w, type, x) {
    if (PRIMITIVES[type]) w.primitive(type, x === undefined ? 0 : x);
    else if (type === "string") w.string(x || "");
    else this.write(w, type, x);
  }
}

class CdrWriter {
  constructor() {
    this.buffer = new ArrayBuffer(256);
    this.view = new DataView(this.buffer);
    this.offset = 4;
    this.view.setUint8(1, 1);  // CDR_LE: 0x00 0x01, options 0x00 0x00
  }
  reserve(n) {
    if (this.offset + n <= this.buffer.byteLength) return;
    const bigger = new ArrayBuffer(Math.max(2 * this.buffer.byteLength, this.offset + n));
    new Uint8Array(bigger).set(new Uint8Array(this.buffer));
    this.buffer = bigger;
    this.view = new DataView(bigger);
  }
  align(size) {
    const pad = (size - ((this.offset - 4) % size)) % size;  // from the end of the header
    this.reserve(pad);
    this.offset += pad;  // the padding bytes stay 0
  }
  primitive(type, x) {
    const p = PRIMITIVES[type];
    this.align(p.size);
    this.reserve(p.size);
    p.write(this.view, this.offset, x);
    this.offset += p.size;
  }
  uint32(x) { this.primitive("uint32", x); }
  string(s) {
    const bytes = new TextEncoder().encode(s);
    this.uint32(bytes.length + 1);
    this.reserve(bytes.length + 1);
    new Uint8Array(this.buffer, this.offset, bytes.length).set(bytes);
    this.offset += bytes.length + 1;
  }
  bytes() { return new Uint8Array(this.buffer, 0, this.offset).slice(); }
}

module.exports = { Package, parseMsg };

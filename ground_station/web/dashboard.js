// quadswarm dashboard: receives the state 25 times a second (GET /api/stream), draws the arena, the
// error plot, the agents' health and the events; the controls POST to the
// API (docs/dashboard.md), which validates exactly as the ground_station CLI.
"use strict";

const POLL_MS = 40;            // 25 requests/s at most
const TRAIL_POINTS = 250;      // per vehicle: 10 s at 25 Hz
const PLOT_WINDOW_S = 120;     // simulated seconds on the error plot
const MODE_COLOUR = { waiting: "#9aa3ad", active: "#1f6feb", failsafe: "#d1242f" };

const $ = (id) => document.getElementById(id);
const arena = $("arena"), plot = $("plot");
const actx = arena.getContext("2d"), pctx = plot.getContext("2d");

const dashboard = {          // read by the browser test (tests/browser/)
  state: null,
  updates: 0,                // states drawn
  drawn: [],                 // [{id, x, y}] screen positions of the last frame (CSS px)
  view: { cx: 0, cy: 0, scale: 40 },  // world centre (m) and px per m
  worldToScreen: (x, y) => worldToScreen(x, y),
  screenToWorld: (px, py) => screenToWorld(px, py),
  rate: 0,                   // states received per second (new simulated times)
  fps: 0,                    // frames drawn per second
  lastMessage: "",
};
window.dashboard = dashboard;

const trails = new Map();    // id -> [[x, y], ...]
let history = { t: [], max: [], rms: [], sep: [] };
let tolerance = 0.05;
let lastTime = null, lastEvent = 0, eventsBusy = false;
let rateCount = 0, rateSince = performance.now();
let drag = null;             // {id, radius, x, y, moved}
let hovering = false;        // the pointer is on the map
let lastHealth = 0;          // when the health table was last rebuilt (ms)

// ---- view: world metres <-> canvas pixels ----------------------------------
function canvasSize(c) {
  const r = c.getBoundingClientRect(), dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(r.width * dpr)), h = Math.max(1, Math.round(r.height * dpr));
  if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
  return { w: r.width, h: r.height, dpr };
}
function worldToScreen(x, y) {
  const r = arena.getBoundingClientRect(), v = dashboard.view;
  return { x: r.width / 2 + (x - v.cx) * v.scale, y: r.height / 2 - (y - v.cy) * v.scale };
}
function screenToWorld(px, py) {
  const r = arena.getBoundingClientRect(), v = dashboard.view;
  return { x: v.cx + (px - r.width / 2) / v.scale, y: v.cy - (py - r.height / 2) / v.scale };
}
// Fits the vehicles, goal and obstacles with a margin; changes only when
// something leaves the view or fills less than a third of it, so a click
// lands where it was aimed.
function fitView(s) {
  const xs = [], ys = [];
  for (const v of s.vehicles) { xs.push(v.position[0]); ys.push(v.position[1]); }
  const m = s.mission;
  if (m && m.goal) { xs.push(m.goal[0]); ys.push(m.goal[1]); }
  if (m) for (const o of m.obstacles) { xs.push(o.x - o.radius, o.x + o.radius); ys.push(o.y - o.radius, o.y + o.radius); }
  if (!xs.length) return;
  const r = arena.getBoundingClientRect();
  const x0 = Math.min(...xs) - 2, x1 = Math.max(...xs) + 2, y0 = Math.min(...ys) - 2, y1 = Math.max(...ys) + 2;
  const want = Math.min(r.width / Math.max(x1 - x0, 6), r.height / Math.max(y1 - y0, 6));
  const v = dashboard.view;
  const tl = screenToWorld(0, 0), br = screenToWorld(r.width, r.height);
  const outside = x0 < tl.x || x1 > br.x || y1 > tl.y || y0 < br.y;
  // Zooming in waits while the pointer is on the map: a click lands where it was aimed.
  const small = !hovering && (x1 - x0) * v.scale < r.width / 3 && (y1 - y0) * v.scale < r.height / 3;
  if (outside || small || dashboard.updates === 0) {
    v.scale = want; v.cx = (x0 + x1) / 2; v.cy = (y0 + y1) / 2;
  }
}

// ---- drawing -----------------------------------------------------------------
function edgeColour(err) {
  // green within the settle tolerance, to red at 0.5 m
  const a = Math.min(1, Math.max(0, (Math.abs(err) - tolerance) / (0.5 - tolerance)));
  if (Math.abs(err) <= tolerance) return "#2da44e";
  const r = Math.round(45 + a * (209 - 45)), g = Math.round(164 - a * (164 - 36)), b = Math.round(78 - a * (78 - 47));
  return `rgb(${r},${g},${b})`;
}
function gridStep(scale) {
  for (const s of [0.5, 1, 2, 5, 10, 20, 50]) if (s * scale >= 40) return s;
  return 100;
}
function drawArena(s) {
  const { w, h, dpr } = canvasSize(arena);
  actx.setTransform(dpr, 0, 0, dpr, 0, 0);
  actx.clearRect(0, 0, w, h);
  const v = dashboard.view;
  // grid and labels
  const step = gridStep(v.scale), tl = screenToWorld(0, 0), br = screenToWorld(w, h);
  actx.strokeStyle = "#eceff2"; actx.fillStyle = "#9aa3ad"; actx.lineWidth = 1; actx.font = "10px sans-serif";
  for (let x = Math.ceil(tl.x / step) * step; x <= br.x; x += step) {
    const p = worldToScreen(x, 0); actx.beginPath(); actx.moveTo(p.x, 0); actx.lineTo(p.x, h); actx.stroke();
    actx.fillText(`${+x.toFixed(1)}`, p.x + 2, h - 3);
  }
  for (let y = Math.ceil(br.y / step) * step; y <= tl.y; y += step) {
    const p = worldToScreen(0, y); actx.beginPath(); actx.moveTo(0, p.y); actx.lineTo(w, p.y); actx.stroke();
    actx.fillText(`${+y.toFixed(1)}`, 2, p.y - 2);
  }
  if (s.world_known) {  // world limits
    const a = worldToScreen(s.limits.x_min, s.limits.y_max), b = worldToScreen(s.limits.x_max, s.limits.y_min);
    actx.strokeStyle = "#c2c8cf"; actx.setLineDash([6, 4]); actx.strokeRect(a.x, a.y, b.x - a.x, b.y - a.y); actx.setLineDash([]);
  }
  const m = s.mission;
  // obstacles
  if (m) for (const o of m.obstacles) {
    const dragged = drag && drag.id === o.id && drag.moved;
    const c = worldToScreen(dragged ? drag.x : o.x, dragged ? drag.y : o.y);
    actx.beginPath(); actx.arc(c.x, c.y, Math.max(2, o.radius * v.scale), 0, 2 * Math.PI);
    actx.fillStyle = dragged ? "rgba(120,120,120,0.25)" : "rgba(90,98,108,0.35)"; actx.fill();
    actx.strokeStyle = "#5a626c"; actx.stroke();
    actx.fillStyle = "#2b3137"; actx.fillText(`obstacle ${o.id}`, c.x - 20, c.y + 3);
  }
  // goal
  if (m && m.goal) {
    const g = worldToScreen(m.goal[0], m.goal[1]);
    actx.strokeStyle = "#8250df"; actx.lineWidth = 2;
    actx.beginPath(); actx.moveTo(g.x - 8, g.y - 8); actx.lineTo(g.x + 8, g.y + 8); actx.moveTo(g.x + 8, g.y - 8); actx.lineTo(g.x - 8, g.y + 8); actx.stroke();
    actx.beginPath(); actx.arc(g.x, g.y, 11, 0, 2 * Math.PI); actx.stroke(); actx.lineWidth = 1;
    actx.fillStyle = "#8250df"; actx.fillText("goal", g.x + 13, g.y - 6);
  }
  // trails: one path for all of them (one stroke, not one per vehicle)
  actx.strokeStyle = "rgba(31,111,235,0.25)";
  actx.beginPath();
  for (const [, pts] of trails) {
    if (pts.length < 2) continue;
    let p = worldToScreen(pts[0][0], pts[0][1]); actx.moveTo(p.x, p.y);
    for (let i = 1; i < pts.length; ++i) { p = worldToScreen(pts[i][0], pts[i][1]); actx.lineTo(p.x, p.y); }
  }
  actx.stroke();
  // formation edges, coloured by |L_ijd - L_ij|: one path per colour step
  // (10 steps from the tolerance to 0.5 m), not one stroke per edge
  const pos = new Map(s.vehicles.map((q) => [q.id, q.position]));
  actx.lineWidth = s.vehicles.length > 30 ? 1 : 2;
  const buckets = new Map();
  for (const [i, j, , err] of s.errors.pairs) {
    const a = pos.get(i), b = pos.get(j);
    if (!a || !b) continue;
    const step = Math.abs(err) <= tolerance ? -1 : Math.min(10, Math.round(10 * (Math.abs(err) - tolerance) / (0.5 - tolerance)));
    if (!buckets.has(step)) buckets.set(step, []);
    buckets.get(step).push(a, b);
  }
  for (const [step, ends] of buckets) {
    actx.strokeStyle = step < 0 ? edgeColour(0) : edgeColour(tolerance + step / 10 * (0.5 - tolerance) + 1e-9);
    actx.beginPath();
    for (let k = 0; k < ends.length; k += 2) {
      const pa = worldToScreen(ends[k][0], ends[k][1]), pb = worldToScreen(ends[k + 1][0], ends[k + 1][1]);
      actx.moveTo(pa.x, pa.y); actx.lineTo(pb.x, pb.y);
    }
    actx.stroke();
  }
  actx.lineWidth = 1;
  // vehicles: body, heading (yaw), id
  const r = Math.max(3, Math.min(9, 0.18 * v.scale)), labels = s.vehicles.length <= 30 || v.scale > 30;
  const leader = m ? m.formation.leader : 0;
  dashboard.drawn = [];
  const byMode = new Map();
  for (const q of s.vehicles) {
    const p = worldToScreen(q.position[0], q.position[1]);
    dashboard.drawn.push({ id: q.id, x: p.x, y: p.y });
    if (!byMode.has(q.mode)) byMode.set(q.mode, []);
    byMode.get(q.mode).push(p);
  }
  for (const [mode, pts] of byMode) {  // bodies: one fill per mode
    actx.fillStyle = MODE_COLOUR[mode] || "#000";
    actx.beginPath();
    for (const p of pts) { actx.moveTo(p.x + r, p.y); actx.arc(p.x, p.y, r, 0, 2 * Math.PI); }
    actx.fill();
  }
  actx.strokeStyle = "#1d232a"; actx.beginPath();  // headings (yaw): one stroke
  s.vehicles.forEach((q, k) => {
    const p = dashboard.drawn[k], yaw = q.yaw || 0;
    actx.moveTo(p.x, p.y); actx.lineTo(p.x + Math.cos(yaw) * (r + 7), p.y - Math.sin(yaw) * (r + 7));
  });
  actx.stroke();
  actx.fillStyle = "#1d232a";
  s.vehicles.forEach((q, k) => {
    const p = dashboard.drawn[k];
    if (q.id === leader) { actx.strokeStyle = "#8250df"; actx.lineWidth = 2; actx.beginPath(); actx.arc(p.x, p.y, r + 3, 0, 2 * Math.PI); actx.stroke(); actx.lineWidth = 1; }
    if (labels) actx.fillText(String(q.id), p.x + r + 2, p.y - r);
  });
  if (!s.vehicles.length) {
    actx.fillStyle = "#6b7480"; actx.font = "16px sans-serif";
    actx.fillText(s.world_known ? "waiting for states…" : "no swarm on this DDS domain yet", 20, 30);
  }
}

function drawPlot() {
  const { w, h, dpr } = canvasSize(plot);
  pctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  pctx.clearRect(0, 0, w, h);
  const left = 44, right = w - 8, top = 8, bottom = h - 18;
  // log scale 1 mm .. 20 m: errors and separations on one axis
  const ymin = Math.log10(1e-3), ymax = Math.log10(20);
  const Y = (v) => bottom - (Math.log10(Math.max(v, 1e-3)) - ymin) / (ymax - ymin) * (bottom - top);
  const n = history.t.length, tEnd = n ? history.t[n - 1] : 0, tStart = Math.max(n ? history.t[0] : 0, tEnd - PLOT_WINDOW_S);
  const X = (t) => left + (t - tStart) / Math.max(1e-6, tEnd - tStart) * (right - left);
  pctx.font = "10px sans-serif"; pctx.fillStyle = "#6b7480"; pctx.strokeStyle = "#eceff2";
  for (const v of [0.001, 0.01, 0.1, 1, 10]) {
    const y = Y(v); pctx.beginPath(); pctx.moveTo(left, y); pctx.lineTo(right, y); pctx.stroke();
    pctx.fillText(`${v} m`, 2, y + 3);
  }
  pctx.fillText(`t = ${tStart.toFixed(0)} … ${tEnd.toFixed(0)} s`, left, h - 4);
  pctx.strokeStyle = "#2da44e"; pctx.setLineDash([5, 4]);
  pctx.beginPath(); pctx.moveTo(left, Y(tolerance)); pctx.lineTo(right, Y(tolerance)); pctx.stroke(); pctx.setLineDash([]);
  const series = [["max", "#d1242f", "max pair error"], ["rms", "#e08a00", "rms pair error"], ["sep", "#1f6feb", "min separation"]];
  let lx = right - 330;
  for (const [key, colour, label] of series) {
    pctx.strokeStyle = colour; pctx.beginPath();
    let started = false;
    for (let i = 0; i < n; ++i) {
      if (history.t[i] < tStart || history[key][i] === null) continue;
      const x = X(history.t[i]), y = Y(history[key][i]);
      if (!started) { pctx.moveTo(x, y); started = true; } else pctx.lineTo(x, y);
    }
    pctx.stroke();
    pctx.fillStyle = colour; pctx.fillText(label, lx, top + 10); lx += 105;
  }
  pctx.fillStyle = "#2da44e"; pctx.fillText(`tolerance ${tolerance} m`, left + 4, Y(tolerance) - 3);
}

function fmt(v, digits) { return v === null || v === undefined ? "—" : Number(v).toFixed(digits); }

function updatePanels(s) {
  $("scenario").textContent = s.scenario || "—";
  $("simtime").textContent = fmt(s.time, 2);
  $("clock").textContent = s.clock || "—";
  $("speed").textContent = s.speed > 0 ? fmt(s.speed, 2) : "—";
  $("link").textContent = s.connected ? `${s.vehicles.length} vehicles` : "no states";
  $("link").className = s.connected ? "" : "down";
  const e = s.errors;
  $("errors").textContent = `max ${fmt(e.max, 3)} · rms ${fmt(e.rms, 3)} · goal ${fmt(e.goal, 3)} · min sep ${fmt(e.min_separation, 2)} m`;
  const m = s.mission;
  if (m) {
    const goal = m.goal ? `(${fmt(m.goal[0], 2)}, ${fmt(m.goal[1], 2)})` : "none";
    $("mission").textContent = `formation '${m.formation.name}' rev ${m.revisions.formation}, leader ${m.formation.leader}; ` +
      `goal ${goal} rev ${m.revisions.goal}; ${m.obstacles.length} obstacles rev ${m.revisions.obstacles}`;
    const sel = $("leader"), ids = m.formation.members.join(",");
    if (sel.dataset.ids !== ids) {
      sel.dataset.ids = ids; sel.textContent = "";
      for (const id of m.formation.members) { const o = document.createElement("option"); o.value = o.textContent = id; sel.appendChild(o); }
    }
    if (document.activeElement !== sel) sel.value = String(m.formation.leader);
  }
  // controls: enabled only when this server may change the mission
  const enabled = s.controls.enabled;
  for (const el of document.querySelectorAll("#controls input, #controls select, #controls button")) el.disabled = !enabled;
  $("readonly").hidden = enabled;
  $("readonly").textContent = enabled ? "" : `Controls disabled: ${s.controls.reason}`;
  // health: rebuilding 100 rows is the costliest part of a frame; twice a second is enough to read
  const now = performance.now();
  if (now - lastHealth < 500) return;
  lastHealth = now;
  const modes = new Map(s.vehicles.map((q) => [q.id, q.mode]));
  const rows = [];
  for (const a of s.health) {
    const bad = (c) => (c ? " class=bad" : "");
    rows.push(`<tr><td>${a.id}</td><td${bad(modes.get(a.id) !== "active" || a.failsafe_hold)}>${a.failsafe_hold ? "hold" : (modes.get(a.id) || "?")}</td>` +
      `<td>${fmt(a.loop_period * 1e3, 1)}</td><td${bad(a.state_age > 0.1)}>${fmt(a.state_age * 1e3, 1)}</td>` +
      `<td${bad(a.neighbours_lost > 0)}>${a.neighbours_lost}</td><td${bad(a.rejects > 0)}>${a.rejects}</td>` +
      `<td${bad(a.overruns > 0)}>${a.overruns}</td><td${bad(a.age > 1)}>${fmt(a.age, 1)}</td></tr>`);
  }
  const html = rows.join("");
  const body = $("health").tBodies[0];
  if (body.dataset.html !== html) { body.innerHTML = html; body.dataset.html = html; }
}

function addHistory(s) {
  if (s.time === null) return;
  const n = history.t.length;
  if (n && s.time + 1e-9 < history.t[n - 1]) { history = { t: [], max: [], rms: [], sep: [] }; trails.clear(); }  // restarted
  if (!n || s.time >= history.t[history.t.length - 1] + 0.1 - 1e-9) {
    history.t.push(s.time); history.max.push(s.errors.max); history.rms.push(s.errors.rms); history.sep.push(s.errors.min_separation);
    if (history.t.length > 6000) for (const k of ["t", "max", "rms", "sep"]) history[k].shift();
  }
}

function addTrails(s) {
  if (s.time === lastTime) return;
  for (const q of s.vehicles) {
    let t = trails.get(q.id);
    if (!t) { t = []; trails.set(q.id, t); }
    t.push([q.position[0], q.position[1]]);
    while (t.length > (s.vehicles.length > 30 ? TRAIL_POINTS / 4 : TRAIL_POINTS)) t.shift();  // 2.5 s each above 30 vehicles
  }
}

// ---- polling -------------------------------------------------------------------
async function fetchEvents() {
  if (eventsBusy) return;
  eventsBusy = true;
  try {
    const r = await fetch(`/api/events?since=${lastEvent}`);
    const j = await r.json();
    const list = $("events");
    for (const e of j.events) {
      const li = document.createElement("li");
      li.className = e.kind;
      li.textContent = `t=${fmt(e.time, 2)} ${e.kind}: ${e.text}`;
      list.insertBefore(li, list.firstChild);
      lastEvent = Math.max(lastEvent, e.seq);
    }
    while (list.children.length > 300) list.removeChild(list.lastChild);
  } catch (err) {
    // the server went away: the state poll says so
  } finally {
    eventsBusy = false;
  }
}

// Receiving and drawing are decoupled: states arrive at 25 Hz whatever
// the drawing costs; each animation frame draws the newest one (the plot,
// the costliest part with its 6000-point history, at most 5 times a second).
let pending = null, lastPlot = 0, frames = 0;
function receive(s) {
  dashboard.state = s;
  tolerance = s.errors.settle_tolerance;
  if (s.time !== lastTime) rateCount++;
  addTrails(s);
  addHistory(s);
  lastTime = s.time;
  pending = s;
  if (s.last_event > lastEvent) fetchEvents();
}

function countRates() {
  const now = performance.now();
  if (now - rateSince < 1000) return;
  dashboard.rate = rateCount * 1000 / (now - rateSince);
  dashboard.fps = frames * 1000 / (now - rateSince);
  $("rate").textContent = dashboard.rate.toFixed(0);
  $("fps").textContent = dashboard.fps.toFixed(0);
  rateCount = 0; frames = 0; rateSince = now;
}

// The server pushes the state 25 times a second (GET /api/stream, Server-Sent
// Events); the browser reconnects by itself when the stream breaks. Polling
// GET /api/state is the fallback for a browser without EventSource.
function stream() {
  const source = new EventSource("/api/stream");
  source.onmessage = (ev) => {
    try { receive(JSON.parse(ev.data)); } catch (err) { /* a torn event: the next one follows */ }
  };
  source.onerror = () => { $("link").textContent = "reconnecting…"; $("link").className = "down"; };
  setInterval(countRates, 250);
}

async function poll() {
  const started = performance.now();
  try {
    receive(await (await fetch("/api/state", { cache: "no-store" })).json());
  } catch (err) {
    $("link").textContent = "server unreachable"; $("link").className = "down";
  }
  countRates();
  setTimeout(poll, Math.max(0, POLL_MS - (performance.now() - started)));
}

function frame(now) {
  if (pending) {
    const s = pending; pending = null;
    fitView(s);
    drawArena(s);
    if (now - lastPlot > 200) { drawPlot(); lastPlot = now; }
    updatePanels(s);
    dashboard.updates++;
    frames++;
  }
  requestAnimationFrame(frame);
}

async function loadHistory() {
  try {
    const j = await (await fetch("/api/history")).json();
    history = { t: j.time, max: j.max, rms: j.rms, sep: j.min_separation };
    tolerance = j.settle_tolerance;
  } catch (err) { /* starts empty */ }
}

// ---- controls ------------------------------------------------------------------
async function post(item, body) {
  const msg = $("message");
  try {
    const r = await fetch(`/api/${item}`, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
    const j = await r.json();
    if (r.ok) { msg.className = "ok"; msg.textContent = `applied: ${j.applied}`; }
    else { msg.className = "error"; msg.textContent = j.error + (j.problems && j.problems.length > 1 ? ` (also: ${j.problems.slice(1).join("; ")})` : ""); }
    dashboard.lastMessage = msg.textContent;
    return r.ok;
  } catch (err) {
    msg.className = "error"; msg.textContent = `the server did not answer (${err})`;
    dashboard.lastMessage = msg.textContent;
    return false;
  }
}

function clickMode() { return document.querySelector("input[name=clickmode]:checked").value; }
function eventPoint(ev) { const r = arena.getBoundingClientRect(); return { px: ev.clientX - r.left, py: ev.clientY - r.top }; }
function obstacleAt(px, py) {
  const s = dashboard.state;
  if (!s || !s.mission) return null;
  for (const o of s.mission.obstacles) {
    const c = worldToScreen(o.x, o.y);
    if (Math.hypot(px - c.x, py - c.y) <= Math.max(8, o.radius * dashboard.view.scale)) return o;
  }
  return null;
}
const round = (v) => Math.round(v * 1000) / 1000;  // mm: what a click can mean

arena.addEventListener("mouseenter", () => { hovering = true; });
arena.addEventListener("mouseleave", () => { hovering = false; });
arena.addEventListener("mousedown", (ev) => {
  if (ev.button !== 0 || !dashboard.state || !dashboard.state.controls.enabled) return;
  const { px, py } = eventPoint(ev), o = obstacleAt(px, py);
  drag = o ? { id: o.id, radius: o.radius, x: o.x, y: o.y, moved: false, px, py } : { id: null, px, py, moved: false };
});
arena.addEventListener("mousemove", (ev) => {
  if (!drag || drag.id === null) return;
  const { px, py } = eventPoint(ev);
  if (Math.hypot(px - drag.px, py - drag.py) > 3) drag.moved = true;
  const w = screenToWorld(px, py); drag.x = w.x; drag.y = w.y;
  if (dashboard.state) drawArena(dashboard.state);
});
arena.addEventListener("mouseup", (ev) => {
  if (ev.button !== 0 || !drag) return;
  const d = drag; drag = null;
  const { px, py } = eventPoint(ev), w = screenToWorld(px, py);
  if (d.id !== null && d.moved) { post("obstacle", { action: "move", id: d.id, x: round(w.x), y: round(w.y), radius: d.radius }); return; }
  const mode = clickMode();
  if (mode === "remove") { if (d.id !== null) post("obstacle", { action: "remove", id: d.id }); return; }
  if (d.id !== null) return;  // a click on an obstacle without moving it
  if (mode === "add") post("obstacle", { action: "add", x: round(w.x), y: round(w.y), radius: Number($("radius").value) });
  else post("goal", { x: round(w.x), y: round(w.y) });
});
arena.addEventListener("contextmenu", (ev) => {
  const { px, py } = eventPoint(ev), o = obstacleAt(px, py);
  if (!o) return;
  ev.preventDefault();
  if (dashboard.state && dashboard.state.controls.enabled) post("obstacle", { action: "remove", id: o.id });
});
$("cleargoal").addEventListener("click", () => post("clear-goal", {}));
$("formation").addEventListener("click", () => {
  const body = { shape: $("shape").value, spacing: Number($("spacing").value) };
  if ($("density").value !== "auto") body.density = $("density").value;
  post("formation", body);
});
$("setleader").addEventListener("click", () => post("leader", { id: Number($("leader").value) }));

loadHistory().then(() => { if (window.EventSource) stream(); else poll(); requestAnimationFrame(frame); });

// quadswarm dashboard: receives the state 25 times a second (GET /api/stream), draws the arena, the
// error plot, the agents' health and the events; the controls POST to the
// API (docs/dashboard.md), which validates exactly as the ground_station CLI.
"use strict";

const POLL_MS = 40;            // 25 requests/s at most
const TRAIL_POINTS = 250;      // per vehicle: 10 s at 25 Hz
const TRAIL_POINTS_ABOVE_30 = 62;  // 2.5 s each above 30 vehicles
const PLOT_WINDOW_S = 120;     // simulated seconds on the error plot
const MODE_COLOUR = { waiting: "#9aa3ad", active: "#1f6feb", failsafe: "#d1242f" };

const $ = (id) => document.getElementById(id);
const arena = $("arena"), plot = $("plot");
const actx = arena.getContext("2d"), pctx = plot.getContext("2d");

const dashboard = {          // read by the browser test (tests/browser/)
  state: null,
  updates: 0,                // states drawn
  // drawn: [{id, x, y}] screen positions of the last frame (CSS px), defined below
  view: { cx: 0, cy: 0, scale: 40 },  // world centre (m) and px per m
  worldToScreen: (x, y) => worldToScreen(x, y),
  screenToWorld: (px, py) => screenToWorld(px, py),
  rate: 0,                   // states received per second (new simulated times)
  fps: 0,                    // frames drawn per second
  drawnRate: 0,              // received states drawn per second (<= rate)
  thinning: null,            // what the page leaves out to keep up (thinning below)
  lastMessage: "",
};
window.dashboard = dashboard;

const trails = new Map();    // id -> {x, y: Float64Array ring, head, count}
let history = { t: [], max: [], rms: [], sep: [] };
let tolerance = 0.05;
let lastTime = null, lastEvent = 0, eventsBusy = false;
let rateCount = 0, rateSince = performance.now();
let drag = null;             // {id, radius, x, y, moved}
let hovering = false;        // the pointer is on the map
let lastHealth = 0;          // when the health table was last rebuilt (ms)

// ---- view: world metres <-> canvas pixels ----------------------------------
// The arena's border box (CSS px) is read once per frame (and by the event
// handlers): reading it per point forced a layout query for every trail
// point. Copied into plain numbers (a DOMRect's fields are getters into C++),
// with the transform's offsets.
const box = { left: 0, top: 0, width: 800, height: 600 };
let offsetX = 400, offsetY = 300, scale = 40;
function readBox() {
  const r = arena.getBoundingClientRect();
  box.left = r.left; box.top = r.top; box.width = r.width; box.height = r.height;
  viewChanged();
  return box;
}
function viewChanged() {
  scale = view.scale; offsetX = box.width / 2 - view.cx * scale; offsetY = box.height / 2 + view.cy * scale;
}
function canvasSize(c, r) {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(r.width * dpr)), h = Math.max(1, Math.round(r.height * dpr));
  if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
  return { w: r.width, h: r.height, dpr };
}
const view = dashboard.view;
function sx(x) { return offsetX + x * scale; }
function sy(y) { return offsetY - y * scale; }
function worldToScreen(x, y) { readBox(); return { x: sx(x), y: sy(y) }; }
function screenToWorld(px, py) {
  readBox();
  return { x: view.cx + (px - box.width / 2) / view.scale, y: view.cy - (py - box.height / 2) / view.scale };
}
// Fits the vehicles, goal and obstacles with a margin; changes only when
// something leaves the view or fills less than a third of it, so a click
// lands where it was aimed.
function fitView(s) {
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  const take = (x, y) => { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); };
  for (const v of s.vehicles) take(v.position[0], v.position[1]);
  const m = s.mission;
  if (m && m.goal) take(m.goal[0], m.goal[1]);
  if (m) for (const o of m.obstacles) { take(o.x - o.radius, o.y - o.radius); take(o.x + o.radius, o.y + o.radius); }
  if (x0 > x1) return;
  x0 -= 2; x1 += 2; y0 -= 2; y1 += 2;
  const want = Math.min(box.width / Math.max(x1 - x0, 6), box.height / Math.max(y1 - y0, 6));
  const left = view.cx - box.width / 2 / view.scale, right = view.cx + box.width / 2 / view.scale;
  const top = view.cy + box.height / 2 / view.scale, bottom = view.cy - box.height / 2 / view.scale;
  const outside = x0 < left || x1 > right || y1 > top || y0 < bottom;
  // Zooming in waits while the pointer is on the map: a click lands where it was aimed.
  const small = !hovering && (x1 - x0) * view.scale < box.width / 3 && (y1 - y0) * view.scale < box.height / 3;
  if (outside || small || dashboard.updates === 0) {
    view.scale = want; view.cx = (x0 + x1) / 2; view.cy = (y0 + y1) / 2;
    viewChanged();
  }
}

// ---- drawing -----------------------------------------------------------------
const EDGE_STEPS = 10;  // colour steps from the tolerance to 0.5 m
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
// The vehicles' screen positions of the last frame (CSS px), in the order of
// state.vehicles; dashboard.drawn builds its objects from them on request.
let drawnIds = [], drawnX = new Float64Array(0), drawnY = new Float64Array(0);
Object.defineProperty(dashboard, "drawn", {
  get: () => drawnIds.map((id, k) => ({ id, x: drawnX[k], y: drawnY[k] })),
});
const edgeBuckets = Array.from({ length: EDGE_STEPS + 2 }, () => []);  // [index of i, index of j, ...] per colour

function drawGrid(w, h) {
  const step = gridStep(view.scale);
  const xLeft = view.cx - w / 2 / view.scale, xRight = view.cx + w / 2 / view.scale;
  const yBottom = view.cy - h / 2 / view.scale, yTop = view.cy + h / 2 / view.scale;
  actx.strokeStyle = "#eceff2"; actx.fillStyle = "#9aa3ad"; actx.lineWidth = 1; actx.font = "10px sans-serif";
  actx.beginPath();
  for (let x = Math.ceil(xLeft / step) * step; x <= xRight; x += step) { actx.moveTo(sx(x), 0); actx.lineTo(sx(x), h); }
  for (let y = Math.ceil(yBottom / step) * step; y <= yTop; y += step) { actx.moveTo(0, sy(y)); actx.lineTo(w, sy(y)); }
  actx.stroke();
  for (let x = Math.ceil(xLeft / step) * step; x <= xRight; x += step) actx.fillText(`${+x.toFixed(1)}`, sx(x) + 2, h - 3);
  for (let y = Math.ceil(yBottom / step) * step; y <= yTop; y += step) actx.fillText(`${+y.toFixed(1)}`, 2, sy(y) - 2);
}

function drawMission(s) {
  if (s.world_known) {  // world limits
    const l = s.limits;
    actx.strokeStyle = "#c2c8cf"; actx.setLineDash([6, 4]);
    actx.strokeRect(sx(l.x_min), sy(l.y_max), sx(l.x_max) - sx(l.x_min), sy(l.y_min) - sy(l.y_max)); actx.setLineDash([]);
  }
  const m = s.mission;
  if (!m) return;
  for (const o of m.obstacles) {
    const dragged = drag && drag.id === o.id && drag.moved;
    const cx = sx(dragged ? drag.x : o.x), cy = sy(dragged ? drag.y : o.y);
    actx.beginPath(); actx.arc(cx, cy, Math.max(2, o.radius * view.scale), 0, 2 * Math.PI);
    actx.fillStyle = dragged ? "rgba(120,120,120,0.25)" : "rgba(90,98,108,0.35)"; actx.fill();
    actx.strokeStyle = "#5a626c"; actx.stroke();
    actx.fillStyle = "#2b3137"; actx.fillText(`obstacle ${o.id}`, cx - 20, cy + 3);
  }
  if (m.goal) {
    const gx = sx(m.goal[0]), gy = sy(m.goal[1]);
    actx.strokeStyle = "#8250df"; actx.lineWidth = 2;
    actx.beginPath(); actx.moveTo(gx - 8, gy - 8); actx.lineTo(gx + 8, gy + 8); actx.moveTo(gx + 8, gy - 8); actx.lineTo(gx - 8, gy + 8); actx.stroke();
    actx.beginPath(); actx.arc(gx, gy, 11, 0, 2 * Math.PI); actx.stroke(); actx.lineWidth = 1;
    actx.fillStyle = "#8250df"; actx.fillText("goal", gx + 13, gy - 6);
  }
}

// Trails: one path for all of them (one stroke, not one per vehicle), the
// last `points` positions of each. A point closer than `spacing` px to the
// last one drawn is skipped (the newest never is): at 2 px nothing visible
// changes, and a zoomed-out swarm of 256 has most of its 16 000 points there.
function drawTrails(points, spacing) {
  actx.strokeStyle = "rgba(31,111,235,0.25)";
  actx.beginPath();
  const min2 = spacing * spacing;
  for (const t of trails.values()) {
    const n = Math.min(t.count, points);
    if (n < 2) continue;
    let k = (t.head - n + TRAIL_POINTS) % TRAIL_POINTS;
    let px = sx(t.x[k]), py = sy(t.y[k]);
    actx.moveTo(px, py);
    for (let i = 1; i < n; ++i) {
      k = (k + 1) % TRAIL_POINTS;
      const qx = sx(t.x[k]), qy = sy(t.y[k]);
      if (i < n - 1 && (qx - px) * (qx - px) + (qy - py) * (qy - py) < min2) continue;
      actx.lineTo(qx, qy); px = qx; py = qy;
    }
  }
  actx.stroke();
}

// Formation edges, coloured by |L_ijd - L_ij|: one path per colour step, not
// one stroke per edge.
function drawEdges(s, index) {
  for (const b of edgeBuckets) b.length = 0;
  const ids = s.errors.pair_ids, errors = s.errors.pair_errors;
  if (ids.length !== 2 * errors.length) return;
  for (let p = 0; p < errors.length; ++p) {
    const a = index.get(ids[2 * p]), b = index.get(ids[2 * p + 1]);
    if (a === undefined || b === undefined) continue;
    const e = Math.abs(errors[p]);
    const step = e <= tolerance ? 0 : 1 + Math.min(EDGE_STEPS, Math.round(EDGE_STEPS * (e - tolerance) / (0.5 - tolerance)));
    edgeBuckets[step].push(a, b);
  }
  actx.lineWidth = s.vehicles.length > 30 ? 1 : 2;
  edgeBuckets.forEach((ends, step) => {
    if (!ends.length) return;
    actx.strokeStyle = step === 0 ? edgeColour(0) : edgeColour(tolerance + (step - 1) / EDGE_STEPS * (0.5 - tolerance) + 1e-9);
    actx.beginPath();
    for (let k = 0; k < ends.length; k += 2) {
      actx.moveTo(drawnX[ends[k]], drawnY[ends[k]]); actx.lineTo(drawnX[ends[k + 1]], drawnY[ends[k + 1]]);
    }
    actx.stroke();
  });
  actx.lineWidth = 1;
}

// Vehicles: body (one fill per mode), heading (yaw, one stroke), leader ring, id.
function drawVehicles(s) {
  const n = s.vehicles.length;
  const r = Math.max(3, Math.min(9, 0.18 * view.scale)), labels = n <= 30 || view.scale > 30;
  const leader = s.mission ? s.mission.formation.leader : 0;
  for (const mode of Object.keys(MODE_COLOUR).concat(["?"])) {
    actx.beginPath();
    let any = false;
    for (let k = 0; k < n; ++k) {
      const q = s.vehicles[k];
      if ((MODE_COLOUR[q.mode] ? q.mode : "?") !== mode) continue;
      actx.moveTo(drawnX[k] + r, drawnY[k]); actx.arc(drawnX[k], drawnY[k], r, 0, 2 * Math.PI); any = true;
    }
    if (any) { actx.fillStyle = MODE_COLOUR[mode] || "#000"; actx.fill(); }
  }
  actx.strokeStyle = "#1d232a"; actx.beginPath();
  for (let k = 0; k < n; ++k) {
    const yaw = s.vehicles[k].yaw || 0;
    actx.moveTo(drawnX[k], drawnY[k]); actx.lineTo(drawnX[k] + Math.cos(yaw) * (r + 7), drawnY[k] - Math.sin(yaw) * (r + 7));
  }
  actx.stroke();
  actx.fillStyle = "#1d232a";
  for (let k = 0; k < n; ++k) {
    const q = s.vehicles[k];
    if (q.id === leader) { actx.strokeStyle = "#8250df"; actx.lineWidth = 2; actx.beginPath(); actx.arc(drawnX[k], drawnY[k], r + 3, 0, 2 * Math.PI); actx.stroke(); actx.lineWidth = 1; }
    if (labels) actx.fillText(String(q.id), drawnX[k] + r + 2, drawnY[k] - r);
  }
}

function drawArena(s) {
  const { w, h, dpr } = canvasSize(arena, box);
  actx.setTransform(dpr, 0, 0, dpr, 0, 0);
  actx.clearRect(0, 0, w, h);
  const n = s.vehicles.length;
  if (drawnX.length !== n) { drawnX = new Float64Array(n); drawnY = new Float64Array(n); }
  drawnIds = new Array(n);
  const index = new Map();
  for (let k = 0; k < n; ++k) {
    const q = s.vehicles[k];
    drawnIds[k] = q.id; drawnX[k] = sx(q.position[0]); drawnY[k] = sy(q.position[1]);
    index.set(q.id, k);
  }
  drawGrid(w, h);
  drawMission(s);
  const detail = THIN_LEVELS[thinLevel];
  if (detail.trailSpacing) drawTrails(n > 30 ? TRAIL_POINTS_ABOVE_30 : TRAIL_POINTS, detail.trailSpacing);
  drawEdges(s, index);
  drawVehicles(s);
  if (!n) {
    actx.fillStyle = "#6b7480"; actx.font = "16px sans-serif";
    actx.fillText(s.world_known ? "waiting for states…" : "no swarm on this DDS domain yet", 20, 30);
  }
}

function drawPlot() {
  const { w, h, dpr } = canvasSize(plot, plot.getBoundingClientRect());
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

// Writes an element's text only when it changed: an unchanged page needs no
// new layout.
const shown = new Map();
function setText(id, text, className) {
  const last = shown.get(id);
  if (last && last.text === text && last.className === className) return;
  const el = $(id);
  if (!last || last.text !== text) el.textContent = text;
  if (className !== undefined && (!last || last.className !== className)) el.className = className;
  shown.set(id, { text, className });
}

let controlsEnabled = null;
function updatePanels(s) {
  setText("scenario", s.scenario || "—");
  setText("simtime", fmt(s.time, 2));
  setText("clock", s.clock || "—");
  setText("speed", s.speed > 0 ? fmt(s.speed, 2) : "—");
  setText("link", s.connected ? `${s.vehicles.length} vehicles` : "no states", s.connected ? "" : "down");
  const e = s.errors;
  setText("errors", `max ${fmt(e.max, 3)} · rms ${fmt(e.rms, 3)} · goal ${fmt(e.goal, 3)} · min sep ${fmt(e.min_separation, 2)} m`);
  const m = s.mission;
  if (m) {
    const goal = m.goal ? `(${fmt(m.goal[0], 2)}, ${fmt(m.goal[1], 2)})` : "none";
    setText("mission", `formation '${m.formation.name}' rev ${m.revisions.formation}, leader ${m.formation.leader}; ` +
      `goal ${goal} rev ${m.revisions.goal}; ${m.obstacles.length} obstacles rev ${m.revisions.obstacles}`);
    const sel = $("leader"), ids = m.formation.members.join(",");
    if (sel.dataset.ids !== ids) {
      sel.dataset.ids = ids; sel.textContent = "";
      for (const id of m.formation.members) { const o = document.createElement("option"); o.value = o.textContent = id; sel.appendChild(o); }
    }
    if (document.activeElement !== sel && sel.value !== String(m.formation.leader)) sel.value = String(m.formation.leader);
  }
  // controls: enabled only when this server may change the mission
  const enabled = s.controls.enabled;
  if (enabled !== controlsEnabled) {
    controlsEnabled = enabled;
    for (const el of document.querySelectorAll("#controls input, #controls select, #controls button")) el.disabled = !enabled;
    $("readonly").hidden = enabled;
  }
  setText("readonly", enabled ? "" : `Controls disabled: ${s.controls.reason}`);
  // health: twice a second is enough to read (less often when thinned)
  const now = performance.now();
  if (now - lastHealth < THIN_LEVELS[thinLevel].healthMs) return;
  lastHealth = now;
  updateHealth(s);
}

// ---- agents' health ------------------------------------------------------------
// The table holds only the rows in view of its scroll box (with spacer rows
// above and below, each row HEALTH_ROW_PX high): 256 rows rebuilt and laid
// out twice a second cost more than a frame. The heading counts the agents
// and names those with a cell that needs a look, wherever they are scrolled.
const HEALTH_ROW_PX = 18;     // #health td height in dashboard.css
const healthBox = $("healthbox");
let healthScroll = 0, healthHeight = 260, healthRows = [];
function healthRow(a) {
  const bad = (c) => (c ? " class=bad" : "");
  return `<tr><td>${a.id}</td><td${bad(a.modeBad)}>${a.modeText}</td>` +
    `<td>${fmt(a.loop_period * 1e3, 1)}</td><td${bad(a.state_age > 0.1)}>${fmt(a.state_age * 1e3, 1)}</td>` +
    `<td${bad(a.neighbours_lost > 0)}>${a.neighbours_lost}</td><td${bad(a.rejects > 0)}>${a.rejects}</td>` +
    `<td${bad(a.overruns > 0)}>${a.overruns}</td><td${bad(a.age > 1)}>${fmt(a.age, 1)}</td></tr>`;
}
function updateHealth(s) {
  const modes = new Map(s.vehicles.map((q) => [q.id, q.mode]));
  const look = [];
  healthRows = s.health.map((a) => {
    const mode = modes.get(a.id);
    const row = Object.assign({ modeText: a.failsafe_hold ? "hold" : (mode || "?"), modeBad: mode !== "active" || a.failsafe_hold }, a);
    if (row.modeBad || a.state_age > 0.1 || a.neighbours_lost > 0 || a.rejects > 0 || a.overruns > 0 || a.age > 1) look.push(a.id);
    return row;
  });
  const names = look.length > 8 ? `${look.slice(0, 8).join(", ")}, …` : look.join(", ");
  setText("healthsummary", `${healthRows.length} agents` + (look.length ? `, ${look.length} need a look (${names})` : ""));
  renderHealth();
}
function renderHealth() {
  const n = healthRows.length;
  const first = Math.max(0, Math.min(n, Math.floor(healthScroll / HEALTH_ROW_PX) - 2));
  const last = Math.min(n, first + Math.ceil(healthHeight / HEALTH_ROW_PX) + 4);
  const spacer = (rows) => (rows > 0 ? `<tr class=spacer style="height:${rows * HEALTH_ROW_PX}px"><td colspan=8></td></tr>` : "");
  let html = spacer(first);
  for (let k = first; k < last; ++k) html += healthRow(healthRows[k]);
  html += spacer(n - last);
  const body = $("health").tBodies[0];
  if (body.dataset.html !== html) { body.innerHTML = html; body.dataset.html = html; }
}
healthBox.addEventListener("scroll", () => { healthScroll = healthBox.scrollTop; renderHealth(); }, { passive: true });
new ResizeObserver(() => { healthHeight = healthBox.clientHeight; renderHealth(); }).observe(healthBox);

function addHistory(s) {
  if (s.time === null) return;
  const n = history.t.length;
  if (n && s.time + 1e-9 < history.t[n - 1]) { history = { t: [], max: [], rms: [], sep: [] }; trails.clear(); }  // restarted
  if (!n || s.time >= history.t[history.t.length - 1] + 0.1 - 1e-9) {
    history.t.push(s.time); history.max.push(s.errors.max); history.rms.push(s.errors.rms); history.sep.push(s.errors.min_separation);
    if (history.t.length > 6000) for (const k of ["t", "max", "rms", "sep"]) history[k].shift();
  }
}

// Each vehicle's last TRAIL_POINTS positions, in a ring (no allocation per state).
function addTrails(s) {
  if (s.time === lastTime) return;
  for (const q of s.vehicles) {
    let t = trails.get(q.id);
    if (!t) { t = { x: new Float64Array(TRAIL_POINTS), y: new Float64Array(TRAIL_POINTS), head: 0, count: 0 }; trails.set(q.id, t); }
    t.x[t.head] = q.position[0]; t.y[t.head] = q.position[1];
    t.head = (t.head + 1) % TRAIL_POINTS; t.count = Math.min(TRAIL_POINTS, t.count + 1);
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
const PANELS_MS = 200;
let lastPanels = 0;
let pending = null, lastPlot = 0, frames = 0, statesDrawn = 0, lastDrawnTime = null, lastSummary = "", lastDrawAt = 0;
function receive(s) {
  // The stream sends the agents' health with every 12th state only, and the
  // pair errors flat, their ids when they changed (GET /api/state: pairs).
  const last = dashboard.state;
  if (s.health === null) s.health = last ? last.health : [];
  const e = s.errors;
  if (e.pairs) {
    e.pair_ids = e.pairs.flatMap((p) => [p[0], p[1]]); e.pair_errors = e.pairs.map((p) => p[3]);
  } else if (!e.pair_ids) e.pair_ids = last ? last.errors.pair_ids : [];
  dashboard.state = s;
  tolerance = s.errors.settle_tolerance;
  if (s.time !== lastTime) rateCount++;
  addTrails(s);
  addHistory(s);
  lastTime = s.time;
  // A state that shows nothing new (a paused or slow simulator) is drawn
  // once a second only, for the ages in the panels.
  const summary = `${s.time} ${s.connected} ${s.controls.enabled} ${s.last_event} ${s.health === (last && last.health)} ` +
    (s.mission ? `${s.mission.revisions.formation} ${s.mission.revisions.goal} ${s.mission.revisions.obstacles}` : "");
  if (summary !== lastSummary || performance.now() - lastDrawAt > 1000) pending = s;
  lastSummary = summary;
  if (s.last_event > lastEvent) fetchEvents();
}

function countRates() {
  const now = performance.now();
  if (now - rateSince < 1000) return;
  dashboard.rate = rateCount * 1000 / (now - rateSince);
  dashboard.fps = frames * 1000 / (now - rateSince);
  dashboard.drawnRate = statesDrawn * 1000 / (now - rateSince);
  setText("rate", dashboard.rate.toFixed(0));
  setText("fps", dashboard.fps.toFixed(0));
  adaptDetail(dashboard.rate, dashboard.drawnRate, now);
  rateCount = 0; frames = 0; statesDrawn = 0; rateSince = now;
}

// ---- thinning: what the page leaves out when it cannot draw every state ----
// Once a second the page compares the states it drew with the new states it
// received (both counted by the page, so a loaded machine slows both). When
// it drew fewer than KEEP_UP of them for BEHIND_S seconds in a row it thins
// one level more; after `hold` seconds of keeping up it tries one level less,
// and doubles `hold` (up to HOLD_MAX_S) when that step had to be undone
// within `hold`. The header says what is left out whenever anything is, and
// how many of the states it drew; `?thin=N` in the address pins level N.
const THIN_LEVELS = [
  { trailSpacing: 2, plotMs: 200, healthMs: 500, says: "" },
  { trailSpacing: 8, plotMs: 500, healthMs: 1000, says: "coarser trails (a point per 8 px), plot twice and agents' table once a second" },
  { trailSpacing: 0, plotMs: 1000, healthMs: 2000, says: "no trails, plot once a second, agents' table every 2 s" },
];
const KEEP_UP = 0.8, BEHIND_S = 2, HOLD_S = 10, HOLD_MAX_S = 80;
const pinnedLevel = (() => {
  const v = new URLSearchParams(location.search).get("thin");
  const n = v === null ? NaN : Number(v);
  return Number.isInteger(n) && n >= 0 && n < THIN_LEVELS.length ? n : null;
})();
let thinLevel = pinnedLevel === null ? 0 : pinnedLevel;
let behindFor = 0, keptUpFor = 0, hold = HOLD_S, lastStepDown = -Infinity;
function adaptDetail(rate, drawnRate, now) {
  const judged = rate >= 2;  // a paused or waiting swarm sends (almost) no new states: nothing to judge
  const behind = judged && drawnRate < KEEP_UP * rate;
  if (pinnedLevel === null && judged) {
    if (behind) {
      keptUpFor = 0;
      if (++behindFor >= BEHIND_S && thinLevel < THIN_LEVELS.length - 1) {
        if (now - lastStepDown < hold * 1000) hold = Math.min(HOLD_MAX_S, hold * 2);
        thinLevel++; behindFor = 0;
      }
    } else {
      behindFor = 0;
      if (++keptUpFor >= hold && thinLevel > 0) { thinLevel--; keptUpFor = 0; lastStepDown = now; }
    }
  }
  const level = THIN_LEVELS[thinLevel];
  // (a state received at the end of one second may be drawn in the next)
  const drew = `drew ${Math.min(drawnRate, rate).toFixed(0)} of ${rate.toFixed(0)} states/s`;
  let text = "";
  if (thinLevel > 0) text = `thinned to keep up${pinnedLevel !== null ? " (pinned by ?thin)" : ""}: ${level.says} (${drew})`;
  else if (behind && pinnedLevel !== null) text = `not thinned (pinned by ?thin), behind: ${drew}`;
  dashboard.thinning = { level: thinLevel, levels: THIN_LEVELS.length, pinned: pinnedLevel !== null, behind, hold, text };
  $("thinning").hidden = !text;
  setText("thinning", text);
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

// One draw per animation frame, of the newest state.
function frame(now) {
  if (pending) {
    const s = pending; pending = null;
    lastDrawAt = now;
    readBox();
    fitView(s);
    drawArena(s);
    if (now - lastPlot > THIN_LEVELS[thinLevel].plotMs) { drawPlot(); lastPlot = now; }
    // The texts at most 5 times a second: a frame that changes the canvas
    // only needs no paint of the page's other tiles.
    if (now - lastPanels >= PANELS_MS) { updatePanels(s); lastPanels = now; }
    dashboard.updates++;
    frames++;
    if (s.time !== lastDrawnTime) { statesDrawn++; lastDrawnTime = s.time; }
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
  if (dashboard.state && !pending) pending = dashboard.state;  // redrawn in the next frame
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

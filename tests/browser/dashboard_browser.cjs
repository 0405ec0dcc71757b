// Drives the dashboard page in Debian's chromium (headless) with puppeteer-core:
//   node dashboard_browser.cjs URL SCREENSHOT.png
// The goal and the obstacle are put at free spots of the map in view (3 m
// from the vehicles and the old goal; the obstacle also 2.5 m from the new
// goal and the way there), named in the printed JSON as "goal" and "obstacle".
// Checks: the page loads without console errors, shows 3 vehicles whose drawn
// positions change, a click on the map sets the goal, an obstacle added from
// the page appears in GET /api/mission; saves a screenshot. Prints one JSON
// line of results; exit 0 when every check held, 1 otherwise (each failure named).
"use strict";
const { launchChromium, reportAndExit } = require("./browser_common.cjs");

const [url, screenshot] = process.argv.slice(2);
const failures = [], consoleErrors = [], result = {};
let expectRejection = false;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function waitFor(page, fn, arg, timeoutMs, what) {
  try {
    await page.waitForFunction(fn, { timeout: timeoutMs, polling: 50 }, arg);
    return true;
  } catch (e) {
    failures.push(`timed out waiting for ${what}`);
    return false;
  }
}

// A click at world coordinates (m): the page's own transform, then a real mouse click.
// The pointer first goes onto the map (the page then holds its zoom), and
// the point is converted again just before the click.
// The map must be where the click lands: clicking a control may have scrolled
// the page (a long event list), so the map is brought back into view first and
// the element under the point is checked.
async function clickWorld(page, x, y) {
  const toScreen = () => page.evaluate((x, y) => {
    const arena = document.getElementById("arena");
    let r = arena.getBoundingClientRect(), s = window.dashboard.worldToScreen(x, y);
    let hit = document.elementFromPoint(r.left + s.x, r.top + s.y);
    if (hit !== arena) {
      arena.scrollIntoView({ block: "start", inline: "start" });
      r = arena.getBoundingClientRect();
      s = window.dashboard.worldToScreen(x, y);
      hit = document.elementFromPoint(r.left + s.x, r.top + s.y);
    }
    return { x: r.left + s.x, y: r.top + s.y, onMap: hit === arena };
  }, x, y);
  let p = await toScreen();
  await page.mouse.move(p.x, p.y);
  await sleep(100);
  p = await toScreen();
  if (!p.onMap) failures.push(`world point (${x}, ${y}) is not on the visible map (screen ${p.x}, ${p.y})`);
  await page.mouse.click(p.x, p.y);
}

// The pointer onto the middle of the map: the page then holds its view.
async function holdView(page) {
  const c = await page.evaluate(() => {
    const arena = document.getElementById("arena");
    arena.scrollIntoView({ block: "start", inline: "start" });
    const r = arena.getBoundingClientRect();
    return { x: r.left + r.width / 2, y: r.top + r.height / 2 };
  });
  await page.mouse.move(c.x, c.y);
  await sleep(300);
}

// A point of the visible map (m, on a mm grid) farthest from `avoid` points
// and segments, at least `clearance` m from each; null if none.
async function freeSpot(page, clearance, avoidSegment) {
  return page.evaluate((clearance, seg) => {
    const d = window.dashboard, s = d.state, r = document.getElementById("arena").getBoundingClientRect();
    const pts = s.vehicles.map((v) => [v.position[0], v.position[1]]);
    if (s.mission && s.mission.goal) pts.push(s.mission.goal);
    const segDist = (x, y) => {
      if (!seg) return Infinity;
      const [ax, ay, bx, by] = seg, dx = bx - ax, dy = by - ay;
      const t = Math.max(0, Math.min(1, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy || 1)));
      return Math.hypot(x - ax - t * dx, y - ay - t * dy);
    };
    let best = null, bestScore = -1;
    for (let i = 1; i < 10; ++i) for (let j = 1; j < 10; ++j) {
      const w = d.screenToWorld(r.width * i / 10, r.height * j / 10);
      const x = Math.round(w.x * 1000) / 1000, y = Math.round(w.y * 1000) / 1000;
      const score = Math.min(segDist(x, y), ...pts.map(([px, py]) => Math.hypot(x - px, y - py)));
      if (score >= clearance && score > bestScore) { best = { x, y }; bestScore = score; }
    }
    return best;
  }, clearance, avoidSegment || null);
}

(async () => {
  const browser = await launchChromium();
  try {
    const page = await browser.newPage();
    // The one 400 the test provokes (the refused obstacle) is logged by the
    // browser as a failed resource: expected then, an error at any other time.
    page.on("console", (m) => {
      if (m.type() !== "error") return;
      const at = (m.location() && m.location().url) || "";
      if (expectRejection && /status of 400/.test(m.text()) && at.endsWith("/api/obstacle")) { result.expected_400_logged = true; return; }
      consoleErrors.push(`${m.text()} (${at})`);
    });
    page.on("pageerror", (e) => consoleErrors.push(`page error: ${e.message}`));
    page.on("requestfailed", (r) => consoleErrors.push(`request failed: ${r.url()} ${r.failure() && r.failure().errorText}`));
    await page.goto(url, { waitUntil: "load", timeout: 30000 });

    // 3 vehicles drawn, and their drawn positions change.
    if (await waitFor(page, () => window.dashboard && window.dashboard.state && window.dashboard.drawn.length === 3 &&
                                  window.dashboard.state.controls.enabled, null, 60000, "3 vehicles drawn and the controls enabled")) {
    }
    // Update rate the page itself measured (its #rate field, states per second).
    await sleep(2500);
    result.updates_per_s = await page.evaluate(() => window.dashboard.rate);
    result.frames_per_s = await page.evaluate(() => window.dashboard.fps);

    // A click sets the goal. The pointer rests on the map first, so that the
    // page holds its view while the points are chosen and clicked (the view
    // otherwise re-fits to the vehicles and the goal as they move).
    await holdView(page);
    const goal = await freeSpot(page, 3.0);
    if (!goal) throw new Error("no free spot for a goal in view");
    result.goal_clicked = goal;
    await clickWorld(page, goal.x, goal.y);
    if (await waitFor(page, () => (window.dashboard.lastMessage || "").length > 0, null, 45000, "an answer to the goal click")) {
      result.goal_message = await page.evaluate(() => window.dashboard.lastMessage);
      if (!result.goal_message.startsWith("applied")) failures.push(`goal click not applied: ${result.goal_message}`);
    }
    await waitFor(page, (g) => {
      const m = window.dashboard.state.mission;
      return m && m.goal && Math.hypot(m.goal[0] - g.x, m.goal[1] - g.y) < 0.1 && m.revisions.goal >= 2;
    }, goal, 45000, "the new goal in the page's state");
    result.goal = await page.evaluate(() => window.dashboard.state.mission.goal);
    // The drawn vehicles move (towards that goal, at least 3 m away: whatever
    // the swarm did before the page was up, it flies now).
    const first = await page.evaluate(() => JSON.stringify(window.dashboard.drawn));
    result.vehicles_moved = await waitFor(page, (before) => {
      const b = JSON.parse(before), now = window.dashboard.drawn;
      return now.length === 3 && now.some((v, i) => Math.hypot(v.x - b[i].x, v.y - b[i].y) > 2);
    }, first, 60000, "the drawn vehicles to move");

    // A refused change shows its reason: an obstacle of radius 0.
    const centroid = await page.evaluate(() => {
      const v = window.dashboard.state.vehicles;
      return [v.reduce((a, q) => a + q.position[0], 0) / v.length, v.reduce((a, q) => a + q.position[1], 0) / v.length];
    });
    await holdView(page);
    const obstacle = await freeSpot(page, 2.5, [centroid[0], centroid[1], goal.x, goal.y]);
    if (!obstacle) throw new Error("no free spot for an obstacle in view");
    result.obstacle_clicked = obstacle;
    // The radio buttons by the DOM (a real click would scroll the page to them).
    await page.$eval("input[name=clickmode][value=add]", (e) => { e.checked = true; });
    await page.$eval("#radius", (e) => { e.value = "0"; });
    await page.evaluate(() => { window.dashboard.lastMessage = ""; });
    expectRejection = true;
    await clickWorld(page, obstacle.x, obstacle.y);
    if (await waitFor(page, () => (window.dashboard.lastMessage || "").length > 0, null, 45000, "an answer to the bad obstacle")) {
      result.rejection = await page.$eval("#message", (e) => e.textContent);
      if (!/radius/.test(result.rejection)) failures.push(`refused obstacle shows no reason: ${result.rejection}`);
    }
    await sleep(200);  // the console message of that 400 comes after the answer
    expectRejection = false;
    // An obstacle added from the page appears in GET /api/mission. The view
    // may have moved since the refused click (the page's layout changed with
    // its message; seen once beside a loaded suite: the point was 53 px above
    // the window): hold it again and choose the spot in the view as it is now.
    await page.$eval("#radius", (e) => { e.value = "0.4"; });
    await page.evaluate(() => { window.dashboard.lastMessage = ""; });
    await holdView(page);
    const spot = await freeSpot(page, 2.5, [centroid[0], centroid[1], goal.x, goal.y]);
    if (spot) Object.assign(obstacle, spot);
    result.obstacle_clicked = obstacle;
    await clickWorld(page, obstacle.x, obstacle.y);
    if (!await waitFor(page, () => (window.dashboard.lastMessage || "").startsWith("applied"), null, 45000, "the obstacle to be applied"))
      failures.push(`the page says: ${await page.evaluate(() => window.dashboard.lastMessage)}`);
    const mission = await page.evaluate(async () => (await fetch("/api/mission")).json());
    result.obstacles = mission.obstacles;
    if (!mission.obstacles.some((o) => Math.hypot(o.x - obstacle.x, o.y - obstacle.y) < 0.1 && Math.abs(o.radius - 0.4) < 1e-9))
      failures.push(`the obstacle is not in GET /api/mission: ${JSON.stringify(mission.obstacles)}`);
    await page.$eval("input[name=clickmode][value=goal]", (e) => { e.checked = true; });
    await sleep(1500);  // a few frames with the obstacle
    await page.screenshot({ path: screenshot });
    result.screenshot = screenshot;
  } catch (e) {
    failures.push(`exception: ${e && e.stack ? e.stack : e}`);
  } finally {
    await browser.close();
  }
  reportAndExit(result, failures, consoleErrors);
})();

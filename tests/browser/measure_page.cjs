// Opens the dashboard in headless chromium for SECONDS and prints what the
// page measured: {"updates_per_s": .., "frames_per_s": .., "vehicles": ..,
// "drawn_per_s": new states drawn, "thinning": the seconds at each thinning
// level, "notice": the page's last notice} (the last three null for a page
// without thinning)
//   node measure_page.cjs URL SECONDS [SCREENSHOT.png]
// (deploy/measure_dashboard.sh samples the server's CPU meanwhile.)
"use strict";
const path = require("path");
const npmDir = process.env.SWARM_NPM_DIR || path.join(process.env.HOME || "/root", ".cache/quadswarm/npm");
const puppeteer = require(path.join(npmDir, "node_modules", "puppeteer-core"));
const [url, seconds, screenshot] = process.argv.slice(2);
(async () => {
  const browser = await puppeteer.launch({
    executablePath: process.env.SWARM_CHROMIUM || "/usr/bin/chromium", headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run"],
    defaultViewport: { width: 1400, height: 900 },
  });
  const page = await browser.newPage();
  await page.goto(url, { waitUntil: "load" });
  await page.waitForFunction(() => window.dashboard && window.dashboard.state && window.dashboard.state.vehicles.length > 0,
                             { timeout: 60000 });
  const rates = [], fps = [], drawn = [], levels = {};
  let notice = null;
  const until = Date.now() + Number(seconds) * 1000;
  await new Promise((r) => setTimeout(r, 1500));
  while (Date.now() < until) {
    await new Promise((r) => setTimeout(r, 1000));
    const m = await page.evaluate(() => [window.dashboard.rate, window.dashboard.fps, window.dashboard.drawnRate,
                                         window.dashboard.thinning]);
    rates.push(m[0]); fps.push(m[1]);
    if (m[2] !== null && m[2] !== undefined) drawn.push(m[2]);  // undefined (null once serialised): a page without thinning
    if (m[3]) { levels[m[3].level] = (levels[m[3].level] || 0) + 1; if (m[3].text) notice = m[3].text; }
  }
  const mean = (a) => a.reduce((x, y) => x + y, 0) / Math.max(1, a.length);
  const out = { updates_per_s: mean(rates), updates_per_s_min: Math.min(...rates), frames_per_s: mean(fps),
                drawn_per_s: drawn.length ? mean(drawn) : null, thinning: Object.keys(levels).length ? levels : null, notice,
                vehicles: await page.evaluate(() => window.dashboard.state.vehicles.length),
                speed: await page.evaluate(() => window.dashboard.state.speed) };
  if (screenshot) await page.screenshot({ path: screenshot });
  await browser.close();
  console.log(JSON.stringify(out));
})().catch((e) => { console.error(e); process.exit(1); });

// Opens the dashboard in headless chromium for SECONDS and prints what the
// page measured: {"updates_per_s": .., "frames_per_s": .., "vehicles": ..}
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
  const rates = [], fps = [];
  const until = Date.now() + Number(seconds) * 1000;
  await new Promise((r) => setTimeout(r, 1500));
  while (Date.now() < until) {
    await new Promise((r) => setTimeout(r, 1000));
    const m = await page.evaluate(() => [window.dashboard.rate, window.dashboard.fps]);
    rates.push(m[0]); fps.push(m[1]);
  }
  const mean = (a) => a.reduce((x, y) => x + y, 0) / Math.max(1, a.length);
  const out = { updates_per_s: mean(rates), updates_per_s_min: Math.min(...rates), frames_per_s: mean(fps),
                vehicles: await page.evaluate(() => window.dashboard.state.vehicles.length),
                speed: await page.evaluate(() => window.dashboard.state.speed) };
  if (screenshot) await page.screenshot({ path: screenshot });
  await browser.close();
  console.log(JSON.stringify(out));
})().catch((e) => { console.error(e); process.exit(1); });

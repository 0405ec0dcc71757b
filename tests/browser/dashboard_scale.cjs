// The dashboard at swarm size in Debian's chromium (headless), driven by
// puppeteer-core:   node dashboard_scale.cjs URL VEHICLES
// Every check compares what the page drew with what the page itself
// received and said (its counters, once a second), never with the wall
// clock, so a loaded machine changes the figures but not the verdict:
//   as it comes  all VEHICLES drawn; the notice over the map is what
//                dashboard.thinning says, visible exactly when it says
//                something; the page never stays behind (drew fewer than 80 %
//                of the new states it received) at full detail for longer
//                than it takes to thin (BEHIND_S + 2 samples); over the phase
//                it drew at least half of what it received; the agents'
//                table names VEHICLES agents and shows the last one when
//                scrolled to the end;
//   slowed down  the main thread throttled 20x (CDP): the page falls behind,
//                thins, and says so ("thinned" in the visible notice);
//   released     throttling off: a page that keeps up at a thinned level for
//                longer than its own hold (dashboard.thinning.hold) has
//                tried one level less (checked in the first phase too).
// Prints one JSON line of results (the samples included); exit 0 when every
// check held, 1 otherwise (each failure named).
"use strict";
const { launchChromium, reportAndExit } = require("./browser_common.cjs");

const [url, vehiclesArg] = process.argv.slice(2);
const vehicles = Number(vehiclesArg);
const failures = [], consoleErrors = [], result = {};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const KEEP_UP = 0.8;       // as the page's own rule (dashboard.js)
const BEHIND_S = 2;

// One sample a second of what the page counted and what its notice shows.
async function sample(page) {
  return page.evaluate(() => {
    const d = window.dashboard, el = document.getElementById("thinning"), r = el.getBoundingClientRect();
    return {
      rate: d.rate, drawn: d.drawnRate, fps: d.fps, level: d.thinning ? d.thinning.level : null, hold: d.thinning ? d.thinning.hold : null,
      levels: d.thinning ? d.thinning.levels : null, said: d.thinning ? d.thinning.text : null,
      shown: el.hidden ? "" : el.textContent, visible: !el.hidden && r.width > 0 && r.height > 0,
    };
  });
}
async function samples(page, seconds) {
  const out = [];
  for (let i = 0; i < seconds; ++i) {
    await sleep(1000);
    out.push(await sample(page));
  }
  return out;
}
const behind = (s) => s.rate >= 2 && s.drawn < KEEP_UP * s.rate;

// Thinned but keeping up for longer than the page's hold (+ 2 samples of
// slack): it must have tried one level less.
function checkStepsBack(list, phase) {
  let run = 0;
  for (let i = 0; i < list.length; ++i) {
    const s = list[i];
    run = s.level > 0 && s.rate >= 2 && !behind(s) && (i === 0 || list[i - 1].level === s.level) ? run + 1 : 0;
    if (run > s.hold + 2) { failures.push(`${phase}: kept up at level ${s.level} for ${run} s (hold ${s.hold} s) without thinning less`); return; }
  }
}

// What the page says is what it does, in every sample.
function checkNotice(list, phase) {
  for (const s of list) {
    if (s.said === null) { failures.push(`${phase}: the page has no dashboard.thinning`); return; }
    if (s.shown !== s.said) { failures.push(`${phase}: the notice shows '${s.shown}' but the page says '${s.said}'`); return; }
    if (Boolean(s.said) !== s.visible) { failures.push(`${phase}: notice '${s.said}' visible=${s.visible}`); return; }
    if (s.level > 0 && !/thinned/.test(s.said)) { failures.push(`${phase}: level ${s.level} but the notice says '${s.said}'`); return; }
  }
}

(async () => {
  const browser = await launchChromium();
  try {
    const page = await browser.newPage();
    page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(`${m.text()} (${(m.location() && m.location().url) || ""})`); });
    page.on("pageerror", (e) => consoleErrors.push(`page error: ${e.message}`));
    await page.goto(url, { waitUntil: "load", timeout: 60000 });
    try {
      await page.waitForFunction((n) => window.dashboard && window.dashboard.drawn.length === n &&
                                        /^(\d+) agents/.test(document.getElementById("healthsummary").textContent) &&
                                        Number(document.getElementById("healthsummary").textContent.split(" ")[0]) === n,
                                 { timeout: 120000, polling: 500 }, vehicles);
    } catch (e) {
      throw new Error(`not ${vehicles} vehicles drawn and agents in the table within 120 s: ` +
                      JSON.stringify(await page.evaluate(() => [window.dashboard.drawn.length, document.getElementById("healthsummary").textContent])));
    }

    // The table holds the rows in view only; scrolled to its end it shows the last agent.
    result.table_rows = await page.evaluate(() => document.querySelectorAll("#health tbody tr:not(.spacer)").length);
    if (result.table_rows >= vehicles) failures.push(`the agents' table holds all ${result.table_rows} rows`);
    await page.evaluate(() => { const b = document.getElementById("healthbox"); b.scrollTop = b.scrollHeight; });
    await sleep(300);
    result.last_row = await page.evaluate(() => {
      const rows = document.querySelectorAll("#health tbody tr:not(.spacer)");
      return rows.length ? Number(rows[rows.length - 1].cells[0].textContent) : null;
    });
    if (result.last_row !== vehicles) failures.push(`scrolled to the end, the table's last row is agent ${result.last_row}`);

    // As it comes: 5 s to settle, then 20 samples.
    await sleep(5000);
    const steady = await samples(page, 20);
    result.steady = steady;
    checkNotice(steady, "as it comes");
    let run = 0, longest = 0;
    for (const s of steady) { run = s.level === 0 && behind(s) ? run + 1 : 0; longest = Math.max(longest, run); }
    if (longest > BEHIND_S + 2) failures.push(`behind at full detail for ${longest} s without thinning`);
    const received = steady.reduce((a, s) => a + s.rate, 0), drawn = steady.reduce((a, s) => a + s.drawn, 0);
    result.drawn_share = received > 0 ? drawn / received : null;
    if (!(received > 0)) failures.push("no new states received");
    else if (drawn < 0.5 * received) failures.push(`drew ${drawn.toFixed(0)} of ${received.toFixed(0)} states received`);

    // Slowed down: the page must fall behind, thin and say so.
    const cdp = await page.target().createCDPSession();
    await cdp.send("Emulation.setCPUThrottlingRate", { rate: 20 });
    const slow = await samples(page, 15);
    result.slowed = slow;
    checkNotice(slow, "slowed down");
    if (!slow.some(behind)) failures.push("throttled 20x the page never fell behind: the test did not test thinning");
    const thinned = slow.filter((s) => s.level > 0 && s.visible && /thinned/.test(s.shown));
    if (!thinned.length) failures.push(`throttled 20x the page never said it thins: ${JSON.stringify(slow.map((s) => s.shown))}`);

    // Released: a page that keeps up again thins less after its hold.
    await cdp.send("Emulation.setCPUThrottlingRate", { rate: 1 });
    const released = await samples(page, 30);
    result.released = released;
    checkNotice(released, "released");
    checkStepsBack(steady, "as it comes");
    checkStepsBack(released, "released");
  } catch (e) {
    failures.push(`exception: ${e && e.stack ? e.stack : e}`);
  } finally {
    await browser.close();
  }
  reportAndExit(result, failures, consoleErrors);
})();

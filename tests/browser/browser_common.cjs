// What the browser scripts share: puppeteer-core from SWARM_NPM_DIR
// (deploy/setup_browser.sh), Debian's chromium launched headless, and the
// one JSON line of results with the exit code.
"use strict";
const path = require("path");
const npmDir = process.env.SWARM_NPM_DIR || path.join(process.env.HOME || "/root", ".cache/quadswarm/npm");
const puppeteer = require(path.join(npmDir, "node_modules", "puppeteer-core"));

function launchChromium() {
  return puppeteer.launch({
    executablePath: process.env.SWARM_CHROMIUM || "/usr/bin/chromium",
    headless: true,
    timeout: 120000,  // the launch: beside a CPU hog and other tests chromium took over 30 s to start
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run", "--window-size=1400,900"],
    defaultViewport: { width: 1400, height: 900 },
  });
}

// Prints `result` with its failures (console errors last) and exits 0 when there were none.
function reportAndExit(result, failures, consoleErrors) {
  if (consoleErrors.length) failures.push(`console errors: ${consoleErrors.join(" | ")}`);
  result.failures = failures;
  console.log(JSON.stringify(result));
  process.exit(failures.length ? 1 : 0);
}

module.exports = { launchChromium, reportAndExit };

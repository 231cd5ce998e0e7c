// Load a postgrasp report/index.html from file:// in headless Chromium and check it:
//   node check.js REPORT_DIR/index.html EXPECTED_RUNS SCREENSHOT.png
// No console error or page error; every task section and EXPECTED_RUNS run rows
// in the DOM; the replay of task1 grasp 6 draws something (pixels off the
// background) and different poses at its first and last frame. Exit 1 on a failure.
const { chromium } = require("playwright-core");
const path = require("path");

(async () => {
  const [file, expected, shot] = [path.resolve(process.argv[2]), Number(process.argv[3]), process.argv[4] || "index.png"];
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"],
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push("console: " + m.text()); });
  page.on("pageerror", (e) => errors.push("page: " + e.message));
  page.on("request", (r) => { if (!r.url().startsWith("file://") && !r.url().startsWith("data:")) errors.push("network: " + r.url()); });
  const t0 = Date.now();
  await page.goto("file://" + file, { waitUntil: "load" });
  const loadMs = Date.now() - t0;
  const result = await page.evaluate(() => {
    const rows = document.querySelectorAll("section[id^=task-] table tr[data-run]").length;
    const tasks = [...document.querySelectorAll("section[id^=task-]")].map((s) => s.id);
    const i = D.runs.findIndex((r) => r.task === "task1" && r.grasp === 6);
    const grab = () => {
      const c = document.getElementById("view");
      const px = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      return Array.from(px);
    };
    if (i < 0) return { rows, tasks, replay: false };
    show(i);
    const s = document.getElementById("scrub");
    s.value = 0; s.dispatchEvent(new Event("input"));
    const first = grab();
    s.value = 1000; s.dispatchEvent(new Event("input"));
    const last = grab();
    const clock = document.getElementById("clock").textContent;
    let drawn = 0, differ = 0;
    for (let k = 3; k < first.length; k += 4) { if (first[k] > 0) drawn++; if (first[k - 1] !== last[k - 1] || first[k] !== last[k]) differ++; }
    return { rows, tasks, replay: true, drawn, differ, clock, runs: D.runs.length };
  });
  await page.screenshot({ path: shot, fullPage: false });
  await page.evaluate(() => document.getElementById("replay").scrollIntoView());
  await page.screenshot({ path: shot.replace(/\.png$/, "_replay.png") });
  await browser.close();
  const fails = [];
  if (errors.length) fails.push("errors: " + errors.join("; "));
  if (result.rows !== expected) fails.push(`run rows ${result.rows}, expected ${expected}`);
  if (!result.replay) fails.push("no replay of task1 grasp 6");
  else {
    if (result.drawn < 1000) fails.push(`the replay canvas is blank (${result.drawn} drawn pixels)`);
    if (result.differ < 200) fails.push(`the arm at the first and last frame look the same (${result.differ} pixels differ)`);
  }
  console.log(`loaded ${file} in ${loadMs} ms: tasks ${result.tasks.join(",")}, ${result.rows} run rows, replay drawn ${result.drawn} px, ` +
    `${result.differ} px differ between t = 0 and ${result.clock}; screenshot ${shot}`);
  const checks = 4;
  console.log(`html check: ${checks - fails.length} passed, ${fails.length} failed`);
  fails.forEach((f) => console.log("FAILED: " + f));
  process.exit(fails.length ? 1 : 0);
})();

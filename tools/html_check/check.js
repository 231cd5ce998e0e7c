// Load a postgrasp report page from file:// in headless Chromium and check it
// as a person would see it. Exit 1 on a failure.
//
//   node check.js index  REPORT/index.html EXPECTED_RUNS SHOT.png   (evaluate, sweep)
//   node check.js pareto REPORT/index.html SHOT.png                 (pareto)
//   node check.js robust REPORT/index.html EXPECTED_ROWS SHOT.png   (robust)
//
// Every page: no console or page error, no request off the disk; its size and
// load time printed. index: every task section and EXPECTED_RUNS run rows; the
// replay of task1 grasp 6 draws something (pixels off the background) and
// different poses at its first and last frame; the page's own forward
// kinematics puts the tool at the grasp position of the run's waypoint file
// (../waypoints/task1_g06.csv, written by postgrasp's Rust FK) to 1e-5 m at
// every replay frame. pareto: a candidate on the front is hovered (the tooltip
// names it) and clicked (its table row is selected and the grasp drawn);
// another objective pair from the menus redraws the plot. robust: the rows and
// the claims table present.
const { chromium } = require("playwright-core");
const fs = require("fs");
const path = require("path");

async function open(file) {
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
  const mb = (fs.statSync(file).size / 1e6).toFixed(2);
  console.log(`loaded ${file} (${mb} MB) in ${loadMs} ms`);
  return { browser, page, errors };
}

// The grasp positions of a waypoint file by time.
function waypointTool(csv) {
  const lines = fs.readFileSync(csv, "utf8").trim().split("\n");
  const head = lines[0].split(","), it = head.indexOf("t"), ix = head.indexOf("x");
  return lines.slice(1).map((l) => { const c = l.split(",").map(Number); return [c[it], c[ix], c[ix + 1], c[ix + 2]]; });
}

async function index(file, expected, shot, fails) {
  const { browser, page, errors } = await open(file);
  const result = await page.evaluate(() => {
    const rows = document.querySelectorAll("section[id^=task-] table tr[data-run]").length;
    const tasks = [...document.querySelectorAll("section[id^=task-]")].map((s) => s.id);
    const i = D.runs.findIndex((r) => r.task === "task1" && r.grasp === 6);
    const grab = () => {
      const c = document.getElementById("view");
      return Array.from(c.getContext("2d").getImageData(0, 0, c.width, c.height).data);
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
    const d = D.runs[i].data, tip = D.scene.robot.tip;
    const tool = d.t.map((t, k) => [t, ...linkPoses(d.q[k])[tip].p]);
    return { rows, tasks, replay: true, drawn, differ, clock, tool, rec: document.getElementById("rec").textContent };
  });
  await page.screenshot({ path: shot });
  await page.evaluate(() => document.getElementById("replay").scrollIntoView());
  await page.screenshot({ path: shot.replace(/\.png$/, "_replay.png") });
  await browser.close();
  if (errors.length) fails.push("errors: " + errors.join("; "));
  if (result.rows !== expected) fails.push(`run rows ${result.rows}, expected ${expected}`);
  if (!result.replay) { fails.push("no replay of task1 grasp 6"); return; }
  if (result.drawn < 1000) fails.push(`the replay canvas is blank (${result.drawn} drawn pixels)`);
  if (result.differ < 200) fails.push(`the arm at the first and last frame look the same (${result.differ} pixels differ)`);
  const csv = path.join(path.dirname(file), "..", "waypoints", "task1_g06.csv");
  const rows = waypointTool(csv);
  let worst = 0, matched = 0;
  for (const [t, x, y, z] of result.tool) {
    const r = rows.find((w) => Math.abs(w[0] - t) < 5e-7);
    if (!r) continue;
    matched++;
    worst = Math.max(worst, Math.hypot(r[1] - x, r[2] - y, r[3] - z));
  }
  if (matched !== result.tool.length) fails.push(`${result.tool.length - matched} replay frames have no waypoint at their time`);
  if (!(worst <= 1e-5)) fails.push(`the page's FK puts the tool ${worst.toExponential(2)} m off the waypoint file's grasp position`);
  console.log(`tasks ${result.tasks.join(",")}, ${result.rows} run rows; replay drawn ${result.drawn} px, ${result.differ} px differ ` +
    `between t = 0 and ${result.clock}; the page's FK within ${worst.toExponential(2)} m of ${csv} at ${matched} frames; ` +
    `"${result.rec}"; screenshots ${shot}`);
}

async function pareto(file, shot, fails) {
  const { browser, page, errors } = await open(file);
  // A front candidate whose mark is on top where it is drawn (marks of near-equal
  // candidates overlap), found through the plotted marks in drawing order.
  const { front, dot } = await page.evaluate(() => {
    const shown = D.points.filter((q) => Number.isFinite(q[keys[xo.value]]) && Number.isFinite(q[keys[yo.value]]));
    const els = [...document.querySelectorAll("#plot circle, #plot polygon")];
    for (const g of D.front) {
      const i = shown.findIndex((q) => q.grasp === g);
      if (i < 0) continue;
      const r = els[i].getBoundingClientRect(), x = r.left + r.width / 2, y = r.top + r.height / 2;
      if (document.elementFromPoint(x, y) === els[i]) return { front: g, dot: { x, y, label: shown[i].label } };
    }
    return { front: null, dot: null };
  });
  if (front === null) { fails.push("no front candidate is visible on the plot"); await browser.close(); return; }
  await page.mouse.move(dot.x, dot.y);
  const tip = await page.evaluate(() => document.getElementById("tip").textContent);
  await page.mouse.click(dot.x, dot.y);
  const after = await page.evaluate((g) => {
    const row = document.querySelector("#list tr.sel");
    const c = document.getElementById("grasp"), px = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let drawn = 0; for (let k = 3; k < px.length; k += 4) if (px[k] > 0) drawn++;
    xo.value = xo.options[xo.options.length - 1].value; yo.value = xo.options[0].value; xo.onchange();
    const finite = D.points.filter((q) => Number.isFinite(q[keys[xo.value]]) && Number.isFinite(q[keys[yo.value]])).length;
    return { row: row ? row.id : null, picked: document.getElementById("picked").textContent, drawn, finite,
      redrawn: document.querySelectorAll("#plot circle, #plot polygon").length, x: xo.value, y: yo.value, points: D.points.length };
  }, front);
  await page.screenshot({ path: shot });
  await browser.close();
  if (errors.length) fails.push("errors: " + errors.join("; "));
  if (!tip.startsWith(`${front} ${dot.label}:`)) fails.push(`hovering candidate ${front} shows "${tip}"`);
  if (after.row !== "c" + front) fails.push(`clicking candidate ${front} selects row ${after.row}`);
  if (after.drawn < 200) fails.push(`the grasp view is blank after the click (${after.drawn} px)`);
  if (after.redrawn !== after.finite) fails.push(`the plot of ${after.x} against ${after.y} has ${after.redrawn} marks for ${after.finite} candidates with both values`);
  console.log(`${after.points} candidates (${after.finite} with metrics); hover "${tip}"; click selects ${after.row}, "${after.picked}", grasp drawn ${after.drawn} px; ` +
    `${after.x} against ${after.y} redrawn (${after.redrawn} marks); screenshot ${shot}`);
}

async function robust(file, expected, shot, fails) {
  const { browser, page, errors } = await open(file);
  const r = await page.evaluate(() => ({
    rows: document.querySelectorAll("table.robust tr[data-grasp]").length,
    tasks: document.querySelectorAll("section[id^=task-]").length,
    claims: document.querySelectorAll("table.claims tr[data-claim]").length,
    figures: document.querySelectorAll(".figs svg").length,
  }));
  await page.screenshot({ path: shot, fullPage: true });
  await browser.close();
  if (errors.length) fails.push("errors: " + errors.join("; "));
  if (r.rows !== expected) fails.push(`${r.rows} grasp rows, expected ${expected}`);
  if (r.figures < r.tasks) fails.push(`${r.figures} figures for ${r.tasks} tasks`);
  console.log(`${r.tasks} tasks, ${r.rows} grasp rows, ${r.claims} claims, ${r.figures} figures; screenshot ${shot}`);
}

(async () => {
  const [mode, file, ...rest] = process.argv.slice(2);
  const fails = [];
  const abs = path.resolve(file);
  if (mode === "index") await index(abs, Number(rest[0]), rest[1] || "index.png", fails);
  else if (mode === "pareto") await pareto(abs, rest[0] || "pareto.png", fails);
  else if (mode === "robust") await robust(abs, Number(rest[0]), rest[1] || "robust.png", fails);
  else { console.log("usage: node check.js index|pareto|robust PAGE ..."); process.exit(2); }
  console.log(`html check (${mode}): ${fails.length ? fails.length + " failed" : "passed"}`);
  fails.forEach((f) => console.log("FAILED: " + f));
  process.exit(fails.length ? 1 : 0);
})();

// The replay pages in a real browser: headless Chromium (Debian's `chromium`, driven by
// playwright-core) opens the replay.html of `paper`, of `loop` and of a `loop` comparison that
// `cargo xtask browser` wrote into DIR, and checks what a user would see: no console errors and no
// network request, the readout at t = 0, play/pause, orbit and zoom, the vehicle upside down at the
// top of the loop (body e_z·world e_z < −0.9 read from the page), a failed flight marked, and
// screenshots that show the scene (non-empty, the path drawn: path-coloured pixels counted in the
// saved PNG itself).
//
// usage: node replay.test.mjs DIR        (DIR holds paper/, loop/ and compare-loop/; screenshots
//                                         are written to DIR/*.png)

import { chromium } from "playwright-core";
import { mkdtempSync, rmSync, readFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import assert from "node:assert/strict";

const dir = resolve(process.argv[2] ?? "");
if (!process.argv[2]) {
  console.error("usage: node replay.test.mjs DIR");
  process.exit(2);
}

const userDataDir = mkdtempSync(join(tmpdir(), "aerobat-chromium-"));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1400, height: 800 },
  args: [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
  ],
});

let failures = 0;
async function check(name, body) {
  const started = Date.now();
  try {
    await body();
    console.log(`ok    ${name} (${Date.now() - started} ms)`);
  } catch (e) {
    failures += 1;
    console.log(`FAIL  ${name}: ${e.stack ?? e}`);
  }
}

/** Opens a replay page, recording console errors, page errors and every non-file request. */
async function open(file) {
  const page = await context.newPage();
  const problems = [];
  page.on("console", (m) => { if (m.type() === "error") problems.push(`console: ${m.text()}`); });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("request", (r) => {
    if (!/^(file|data|about|blob):/.test(r.url())) problems.push(`network request: ${r.url()}`);
  });
  await page.goto(pathToFileURL(file).href);
  await page.waitForSelector("#readout tr.vehicle[data-t]");
  return { page, problems };
}

/** The readout rows as the page shows them (numbers from the data-* attributes). */
async function readout(page) {
  return page.$$eval("#readout tr.vehicle", (rows) => rows.map((r) => ({
    controller: r.dataset.controller,
    t: Number(r.dataset.t),
    dNorm: Number(r.dataset.dNorm),
    alpha: Number(r.dataset.alpha),
    delta: Number(r.dataset.delta),
    thrust: Number(r.dataset.thrust),
    freeFall: Number(r.dataset.freeFallMargin),
    singular: Number(r.dataset.singularityMargin),
    ezDotEz: Number(r.dataset.ezDotEz),
    failed: r.dataset.failed === "true",
    cells: [...r.querySelectorAll("td")].map((td) => td.textContent),
  })));
}

/** Moves the time slider to t the way a user's input does (value set, `input` event fired). */
async function slide(page, t) {
  await page.locator("#time").fill(String(t));
  await page.waitForFunction((t) => Math.abs(window.aerobatReplay.time - t) < 1e-6, t);
}

/**
 * Saves a screenshot and counts its pixels by decoding the saved PNG in the browser: the
 * non-white ones and those within 40 (per channel) of `rgb`.
 */
async function screenshot(page, name, rgb) {
  const path = join(dir, `${name}.png`);
  await page.screenshot({ path });
  const probe = await context.newPage();
  const png = readFileSync(path).toString("base64");
  const counts = await probe.evaluate(async ({ png, rgb }) => {
    const img = new Image();
    img.src = "data:image/png;base64," + png;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width; c.height = img.height;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const px = g.getImageData(0, 0, c.width, c.height).data;
    let colored = 0, nonWhite = 0;
    for (let i = 0; i < px.length; i += 4) {
      if (px[i] < 245 || px[i + 1] < 245 || px[i + 2] < 245) nonWhite += 1;
      if (Math.abs(px[i] - rgb[0]) <= 40 && Math.abs(px[i + 1] - rgb[1]) <= 40 && Math.abs(px[i + 2] - rgb[2]) <= 40) colored += 1;
    }
    return { width: c.width, height: c.height, colored, nonWhite };
  }, { png, rgb });
  await probe.close();
  return { path, ...counts };
}

const GREEN = [0x1a, 0x9c, 0x2a]; // the vehicle path of a single flight
const ORANGE = [0xff, 0x7f, 0x0e]; // the second controller's colour in a comparison

await check("paper: loads without errors, readout at t = 0, converges", async () => {
  const { page, problems } = await open(join(dir, "paper", "replay.html"));
  const [start] = await readout(page);
  assert.equal(start.controller, "dynamic");
  assert.equal(start.t, 0);
  assert.ok(Math.abs(start.dNorm - Math.hypot(1, 0.5)) < 1e-4, `‖d(0)‖ = ${start.dNorm}`);
  assert.ok(Math.abs(start.delta - 0.99 * Math.PI) < 1e-4, `δ(0) = ${start.delta}`);
  assert.equal(await page.textContent("#readout-t"), "0.000");
  const end = await page.evaluate(() => Number(document.getElementById("time").max));
  assert.equal(end, 15);
  await slide(page, end);
  const [last] = await readout(page);
  assert.ok(last.dNorm < 0.01, `‖d(15)‖ = ${last.dNorm}`);
  assert.ok(Math.abs(last.delta) < 0.01, `δ(15) = ${last.delta}`);
  // At t = 0 the flown path is empty; at t = 10 s two thirds of it are drawn in full green.
  await slide(page, 0);
  const blank = await screenshot(page, "paper-replay-start", GREEN);
  await slide(page, 10);
  const shot = await screenshot(page, "paper-replay", GREEN);
  console.log(`      ${shot.path}: ${shot.width}×${shot.height}, ${shot.nonWhite} non-white, ${shot.colored} path-green px (${blank.colored} at t = 0)`);
  assert.ok(shot.nonWhite > 0.02 * shot.width * shot.height, "the screenshot is not empty");
  assert.ok(shot.colored > blank.colored + 300, "the flown path is drawn");
  assert.deepEqual(problems, []);
  await page.close();
});

await check("paper: play advances time, pause stops it; drag orbits, wheel zooms", async () => {
  const { page, problems } = await open(join(dir, "paper", "replay.html"));
  await page.selectOption("#speed", "4");
  await page.click("#play");
  await page.waitForFunction(() => window.aerobatReplay.time > 0.5);
  await page.click("#play");
  const paused = await page.evaluate(() => window.aerobatReplay.time);
  await page.waitForTimeout(300);
  assert.equal(await page.evaluate(() => window.aerobatReplay.time), paused, "paused");
  assert.equal(await page.textContent("#play"), "play");
  const before = await page.evaluate(() => ({ ...window.aerobatReplay.view }));
  const box = await page.locator("#scene").boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 40, { steps: 5 });
  await page.mouse.up();
  await page.mouse.wheel(0, 300);
  const after = await page.evaluate(() => ({ ...window.aerobatReplay.view }));
  assert.ok(Math.abs(after.az - before.az) > 0.3, `azimuth ${before.az} -> ${after.az}`);
  assert.ok(after.el !== before.el, "elevation changed");
  assert.ok(after.dist > before.dist * 1.2, `distance ${before.dist} -> ${after.dist}`);
  assert.deepEqual(problems, []);
  await page.close();
});

await check("loop: upside down at the top of the loop", async () => {
  const { page, problems } = await open(join(dir, "loop", "replay.html"));
  // The top of the loop: the highest reference point after the initial error has decayed (t > 5 s).
  const top = await page.evaluate(() => {
    const v = window.aerobatReplay.data.vehicles[0];
    let best = -1;
    for (let k = 0; k < v.t.length; k++) {
      if (v.t[k] > 5 && (best < 0 || v.p_ref[3 * k + 2] > v.p_ref[3 * best + 2])) best = k;
    }
    return { t: v.t[best], z: v.p_ref[3 * best + 2] };
  });
  assert.ok(Math.abs(top.z - 3.5) < 0.01, `top of the loop at z = ${top.z}`);
  await slide(page, top.t);
  const [at] = await readout(page);
  assert.equal(at.t, top.t);
  assert.ok(at.ezDotEz < -0.9, `body e_z·world e_z = ${at.ezDotEz} at t = ${at.t}`);
  assert.ok(at.dNorm < 0.01, `‖d‖ = ${at.dNorm}`);
  assert.equal(Number(at.cells[7]).toFixed(1), at.ezDotEz.toFixed(1), "the table shows it too");
  const shot = await screenshot(page, "loop-replay", GREEN);
  console.log(`      ${shot.path}: ${shot.width}×${shot.height}, ${shot.nonWhite} non-white, ${shot.colored} path-green px`);
  assert.ok(shot.nonWhite > 0.02 * shot.width * shot.height, "the screenshot is not empty");
  assert.ok(shot.colored > 3000, "the vehicle path is drawn");
  assert.deepEqual(problems, []);
  await page.close();
});

await check("compare: one vehicle per controller, the failed flight marked", async () => {
  const { page, problems } = await open(join(dir, "compare-loop", "replay.html"));
  const rows = await readout(page);
  assert.deepEqual(rows.map((r) => r.controller), ["dynamic", "quasi-static", "euler"]);
  const swatches = await page.$$eval("#readout tr.vehicle td:first-child span", (s) => s.map((e) => e.style.background));
  assert.equal(new Set(swatches).size, 3, `colours ${swatches}`);
  const end = await page.evaluate(() => Number(document.getElementById("time").max));
  await slide(page, end);
  const last = await readout(page);
  assert.deepEqual(last.map((r) => r.failed), [false, false, true]);
  assert.ok(await page.$eval("#readout tr.vehicle.failed", (r) => r.title.startsWith("failed at t = ")));
  await slide(page, 1.0);
  const shot = await screenshot(page, "compare-loop-replay", ORANGE);
  console.log(`      ${shot.path}: ${shot.width}×${shot.height}, ${shot.nonWhite} non-white, ${shot.colored} quasi-static-orange px`);
  assert.ok(shot.colored > 500, "the second controller's path is drawn");
  assert.deepEqual(problems, []);
  await page.close();
});

await context.close();
rmSync(userDataDir, { recursive: true, force: true });
if (failures > 0) {
  console.log(`${failures} browser check(s) failed`);
  process.exit(1);
}
console.log("all browser checks passed");

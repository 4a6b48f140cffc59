// Large meshes on the page (issue 19): frames drawn per second on replay of a finished run in
// the page tests' headless Chromium (software WebGL, SwiftShader), for the seed's 6.2 scene
// (3 ANCF cable elements), a 200- and a 2000-element cable and a 32x32 ANCF plate. The
// measurement is tests/web/fps.mjs (1 s of warm-up, the best of three 2 s windows); the rates
// are printed, and the 2000-element cable and the plate must replay at 25 frames/s or more
// (the target). Then what the level of detail
// draws (web/src/lod.js) is checked against the bodies: every drawn point of the cable and the
// plate is the body's own point by shapes.js at full resolution, the run's position sensors lie
// on the drawn geometry, and the 3-element scene keeps its 8 points per element.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, mkdtempSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from '../../web/node_modules/playwright-core/index.mjs';
import { root, startServer } from './server.mjs';
import { addModel, cableModel, openFinishedRun, plateModel, replayFps } from './fps.mjs';
import * as shapes from '../../web/src/shapes.js';
import * as lod from '../../web/src/lod.js';

let server, browser, page;
const problems = [];
const artifacts = join(root, 'out/web');
const rates = {};
const fmt = (xs) => xs.map((x) => x.toFixed(1)).join(', ');

before(async () => {
  mkdirSync(artifacts, { recursive: true });
  server = await startServer();
  for (const m of [cableModel(200), cableModel(2000), plateModel(32)]) addModel(server, m);
  browser = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), 'flexmbd-chromium-')), {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1400, height: 900 },
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--no-first-run', '--disable-quic'],
  });
  page = browser.pages()[0] ?? await browser.newPage();
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
});

after(async () => {
  console.log('frames drawn per second on replay (headless Chromium, SwiftShader), best of ' +
              'three 2 s windows:\n  ' +
              Object.entries(rates).map(([k, v]) => `${k}: ${v.fps.toFixed(1)} (windows ` +
                                        `${fmt(v.windows)}; ${v.points} points)`).join('\n  ') +
              `\n  load average ${fmt(loadavg())}`);
  await browser?.close();
  await server?.stop();
});

// The target (issue 19): these two replay at 25 frames/s or more in this browser.
const TARGET_FPS = 25;
const TARGETS = { 'lod-cable-2000': TARGET_FPS, 'lod-plate-32x32': TARGET_FPS };

for (const model of ['seed-flexible-cantilever', 'lod-cable-200', 'lod-cable-2000', 'lod-plate-32x32']) {
  test(`${model}: frames drawn per second on replay`, async () => {
    const frames = await openFinishedRun(page, server.url, model);
    // Warmed up for 1 s (shaders compiled, the level of detail picked for the fitted view),
    // then measured over three windows of 2 s: the best counts. The page test's 2 cores are
    // shared with builds and CI runs, and SwiftShader renders on them: a busy moment only ever
    // slows the page down, and the page that cannot draw 25 frames/s misses in every window.
    const r = await replayFps(page, { warmup: 1000, seconds: 2, windows: 3 });
    r.points = await page.evaluate(() => window.flexmbd.viewer.drawables.filter((d) => d.sampler)
      .map((d) => (d.tube ? `${d.tube.n}` : `${d.surface.nu} x ${d.surface.nv}`)).join(', '));
    rates[model] = r;
    await page.screenshot({ path: join(artifacts, `lod-${model}.png`) });
    assert.ok(r.drawn > 0, `${model}: no frame drawn in ${r.seconds} s (${frames} frames)`);
    if (TARGETS[model])
      assert.ok(r.fps >= TARGETS[model], `${model}: ${r.fps.toFixed(1)} frames/s drawn on replay ` +
                `(${r.drawn} in ${r.seconds.toFixed(2)} s; windows ${fmt(r.windows)}), below ` +
                `${TARGETS[model]}; load average ${fmt(loadavg())}`);
    assert.deepEqual(problems, []);
  });
}

// The frame shown, as drawn: the body's drawable (its LOD points and the geometry's
// positions), the frame's q and the run's result row at its t. Replays the last frame first.
async function drawnFrame(name) {
  await page.evaluate(() => {
    const app = window.flexmbd;
    if (!app.paused) document.getElementById('play').click();
    app.cursor = app.frames.length - 1;
    app.newFrame = true;
  });
  await page.waitForFunction(() => window.flexmbd.shown === window.flexmbd.frames.at(-1) &&
                                   !window.flexmbd.newFrame);
  // Two renders more: any level of detail due for the view picked and drawn.
  await page.evaluate(() => new Promise((res) => requestAnimationFrame(() => requestAnimationFrame(res))));
  return page.evaluate((name) => {
    const app = window.flexmbd, v = app.viewer;
    const d = v.drawables.find((x) => x.body.name === name);
    const g = (d.tube ?? d.surface).geometry;
    const row = app.result.t.findIndex((t) => Math.abs(t - app.shown.t) < 1e-9);
    const columns = Object.fromEntries(Object.entries(app.result).filter(([, c]) => Array.isArray(c))
                                                  .map(([k, c]) => [k, c[row]]));
    const out = { body: d.body, q: Array.from(app.shown.q), t: app.shown.t, row: columns,
                  positions: Array.from(g.attributes.position.array), drawCount: g.drawRange.count,
                  pixels: v.visiblePixels(name) };
    if (d.tube) {
      out.n = d.tube.n;
      out.ring = d.tube.k;
      out.s = Array.from({ length: d.tube.n }, (_, k) => d.sampler.s(k));
    } else {
      out.nu = d.surface.nu;
      out.nv = d.surface.nv;
      out.u = Array.from({ length: out.nu }, (_, i) => d.sampler.uv(i, 0)[0]);
      out.v = Array.from({ length: out.nv }, (_, j) => d.sampler.uv(0, j)[1]);
    }
    return out;
  }, name);
}

const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

// Distance of point p from the polyline through points (3 numbers each, count of them).
function fromPolyline(p, pts, count) {
  let best = Infinity;
  for (let i = 0; i + 1 < count; ++i) {
    const a = pts.slice(3 * i, 3 * i + 3), b = pts.slice(3 * i + 3, 3 * i + 6);
    const ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]], ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    const l2 = ab[0] ** 2 + ab[1] ** 2 + ab[2] ** 2;
    const f = l2 > 0 ? Math.min(1, Math.max(0, (ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2]) / l2)) : 0;
    best = Math.min(best, dist(p, [a[0] + f * ab[0], a[1] + f * ab[1], a[2] + f * ab[2]]));
  }
  return best;
}

// Checks the drawn cable of frame f (drawnFrame): the points are screen-resolution ones, each
// drawn section's centre is the cable's point at its s, the run's sensor lies on the drawn
// centreline, and the cable is on screen. Returns the sensor's distance from it.
function checkCable(f) {
  // Screen resolution, not the mesh's: far fewer points than 8 per element, more than the
  // lower bound, the index drawn for exactly them.
  assert.ok(f.n > lod.CURVE_MIN_INTERVALS && f.n < 2000, `${f.n} points along the cable`);
  assert.equal(f.drawCount, (f.n - 1) * f.ring * 6);
  assert.equal(f.s[0], 0);
  assert.equal(f.s[f.n - 1], 1);
  // Each drawn section's centre (the mean of its ring: a round section) is the cable's point
  // at the section's s, by shapes.js at full resolution from the same frame.
  const centres = [];
  let worst = 0;
  for (let i = 0; i < f.n; ++i) {
    const c = [0, 0, 0];
    for (let j = 0; j < f.ring; ++j)
      for (let x = 0; x < 3; ++x) c[x] += f.positions[3 * (i * f.ring + j) + x] / f.ring;
    centres.push(...c);
    if (i > 0) assert.ok(f.s[i] > f.s[i - 1], `s does not increase at point ${i}`);
    worst = Math.max(worst, dist(c, shapes.cablePoint(f.body, f.q, f.s[i]).position));
  }
  assert.ok(worst < 1e-5, `a drawn point is ${worst} m from the cable's own at its s`);
  // The core's position sensor at s = 0.37 (not one of the drawn points) is on the drawn
  // centreline.
  const mid = [f.row['mid.x'], f.row['mid.y'], f.row['mid.z']];
  assert.ok(mid.every(Number.isFinite), JSON.stringify(f.row));
  const off = fromPolyline(mid, centres, f.n);
  assert.ok(off < 1e-5, `the sensor 'mid' at t = ${f.t} is ${off} m from the drawn cable`);
  assert.ok(f.pixels > 300, `${f.pixels} pixels of the cable in view`);
  return off;
}

test('the 2000-element cable as drawn lies on the cable (its shape functions and its sensor)', async () => {
  await openFinishedRun(page, server.url, 'lod-cable-2000');
  const f = await drawnFrame('cable');
  const off = checkCable(f);
  console.log(`lod-cable-2000: ${f.n} points drawn, sensor ${off.toExponential(1)} m from them, ` +
              `${f.pixels} pixels`);
  // Replay does not pick the level of detail again (the view is the same)...
  const picks = () => page.evaluate(() => window.flexmbd.viewer.lodPicks);
  const before = await picks();
  await replayFps(page, { warmup: 0, seconds: 1 });  // any rate
  assert.equal(await picks(), before, 'the level of detail was picked again during replay');
  // ...zooming in does: the camera 3 times closer to the view's centre, more points.
  await page.evaluate(() => {
    const v = window.flexmbd.viewer;
    v.camera.position.sub(v.controls.target).multiplyScalar(1 / 3).add(v.controls.target);
  });
  await page.waitForFunction((p) => window.flexmbd.viewer.lodPicks > p, before);
  const near = await drawnFrame('cable');
  assert.ok(near.n > 1.5 * f.n, `zoomed in: ${near.n} points, ${f.n} before`);
  checkCable(near);
  console.log(`lod-cable-2000 zoomed in 3x: ${near.n} points drawn`);
  assert.deepEqual(problems, []);
});

test('the 32x32 plate as drawn lies on the plate (its shape functions and its sensor)', async () => {
  await openFinishedRun(page, server.url, 'lod-plate-32x32');
  const f = await drawnFrame('sheet');
  assert.ok(f.nu < 32 * 6 + 1 && f.nv < 32 * 6 + 1, `${f.nu} x ${f.nv} points`);
  assert.ok(f.nu > lod.SURFACE_MIN_INTERVALS && f.nv > lod.SURFACE_MIN_INTERVALS, `${f.nu} x ${f.nv} points`);
  assert.equal(f.drawCount, (f.nu - 1) * (f.nv - 1) * 6);
  assert.deepEqual([f.u[0], f.v[0], f.u.at(-1), f.v.at(-1)], [0, 0, 1, 1]);
  const at = (i, j) => f.positions.slice(3 * (j * f.nu + i), 3 * (j * f.nu + i) + 3);
  let worst = 0;
  for (let j = 0; j < f.nv; ++j)
    for (let i = 0; i < f.nu; ++i)
      worst = Math.max(worst, dist(at(i, j), shapes.platePoint(f.body, f.q, f.u[i], f.v[j]).position));
  assert.ok(worst < 1e-5, `a drawn point is ${worst} m from the plate's own at its uv`);
  // The sensor at uv (0.37, 0.81), against the drawn grid's cell there (bilinear).
  const i = f.u.findIndex((u) => u > 0.37) - 1, j = f.v.findIndex((v) => v > 0.81) - 1;
  const a = (0.37 - f.u[i]) / (f.u[i + 1] - f.u[i]), b = (0.81 - f.v[j]) / (f.v[j + 1] - f.v[j]);
  const p = [0, 1, 2].map((x) => (1 - a) * (1 - b) * at(i, j)[x] + a * (1 - b) * at(i + 1, j)[x] +
                                 a * b * at(i + 1, j + 1)[x] + (1 - a) * b * at(i, j + 1)[x]);
  const far = [f.row['far.x'], f.row['far.y'], f.row['far.z']];
  assert.ok(far.every(Number.isFinite), JSON.stringify(f.row));
  assert.ok(dist(p, far) < 1e-4, `the sensor 'far' at t = ${f.t} is ${dist(p, far)} m from the drawn plate`);
  assert.ok(f.pixels > 5000, `${f.pixels} pixels of the plate in view`);
  console.log(`lod-plate-32x32: ${f.nu} x ${f.nv} points drawn, sensor ${dist(p, far).toExponential(1)} m ` +
              `from them, ${f.pixels} pixels`);
  assert.deepEqual(problems, []);
});

test("the seed's 6.2 scene keeps its 8 points per element (3 elements: 25)", async () => {
  await openFinishedRun(page, server.url, 'seed-flexible-cantilever');
  const f = await drawnFrame('beam');
  assert.equal(f.n, 25);
  f.s.forEach((s, k) => assert.ok(Math.abs(s - k / 24) < 1e-12, `point ${k} at s = ${s}`));
  assert.deepEqual(problems, []);
});

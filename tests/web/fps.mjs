// Frame-rate measurement for the page tests: frames drawn per second on replay of a finished
// run, in the page's own playback (paused, the cursor stepped through the received frames one
// per animation frame, in a loop), and the models the measurement is made on.
//
//   const n = await openFinishedRun(page, server.url, 'cable-2000');
//   const { fps, windows } = await replayFps(page, { warmup: 1000, seconds: 2, windows: 3 });
//
// fps counts the frames the page drew (a new frame shown per render), not the animation
// frames the browser offered; with several windows, the best one's.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';

const steel = { density: 7800, youngs_modulus: 2e11, poisson_ratio: 0.3 };

// A short run: `rows` output rows (t = 0 included), 1 ms apart, the solver's part seconds at
// most even for 12 000 coordinates.
const shortSolver = (rows) => ({ t_end: (rows - 1) * 1e-3, integrator: 'hht', step: 1e-3,
                                 output_step: 1e-3 });

/**
 * An ANCF cable of `elements` elements, 2 m long, pinned at one end and falling under gravity;
 * a position sensor at s = 0.37 (`mid`: not on a node for 200 or 2000 elements, and
 * none of the page's samples at 8 per element either).
 */
export function cableModel(elements, rows = 11) {
  return {
    name: `lod-cable-${elements}`,
    description: `tests/web: a ${elements}-element ANCF cable for the page's frame rate`,
    gravity: [0, 0, -9.81],
    bodies: [{ name: 'cable', type: 'beam', from: [0, 0, 0], to: [2, 0, 0], up: [0, 0, 1],
               section: { shape: 'circle', diameter: 0.01 }, material: steel,
               formulation: { type: 'ancf-cable', elements } }],
    joints: [{ name: 'pin', type: 'spherical', a: { body: 'cable', s: 0 }, b: { body: 'ground' } }],
    sensors: [{ name: 'mid', type: 'position', at: { body: 'cable', s: 0.37 } }],
    solver: shortSolver(rows),
  };
}

/** An ANCF plate of n x n elements, 1 m square, hanging from two corners; a sensor inside. */
export function plateModel(n, rows = 6) {
  return {
    name: `lod-plate-${n}x${n}`,
    description: `tests/web: a ${n}x${n}-element ANCF plate for the page's frame rate`,
    gravity: [0, 0, -9.81],
    bodies: [{ name: 'sheet', type: 'plate', origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0],
               thickness: 0.002, material: steel,
               formulation: { type: 'ancf-plate', elements: [n, n] } }],
    joints: [
      { name: 'left', type: 'spherical', a: { body: 'sheet', uv: [0, 0] }, b: { body: 'ground' } },
      { name: 'right', type: 'spherical', a: { body: 'sheet', uv: [1, 0] }, b: { body: 'ground' } },
    ],
    sensors: [{ name: 'far', type: 'position', at: { body: 'sheet', uv: [0.37, 0.81] } }],
    solver: shortSolver(rows),
  };
}

/** Writes a model into the server's models folder (the server reads it on request). */
export function addModel(server, model) {
  writeFileSync(join(server.models, `${model.name}.json`), JSON.stringify(model, null, 2));
  return model.name;
}

/**
 * Opens the page on `model` (?model=), waits for its run to finish and for every output row
 * to have arrived as a frame; returns the number of frames.
 */
export async function openFinishedRun(page, url, model, timeout = 120000) {
  await page.goto(`${url}?model=${encodeURIComponent(model)}`);
  await page.waitForFunction((m) => {
    const a = window.flexmbd;
    return a?.scene?.model === m && a.runStatus?.status === 'done' && a.result?.t?.length > 1 &&
           a.frames.length === a.result.t.length;
  }, model, { timeout, polling: 100 });
  return page.evaluate(() => window.flexmbd.frames.length);
}

/**
 * Replays the received frames in a loop, one per animation frame, through the page's playback
 * cursor (paused first, as the slider does), and counts the frames the page drew: `warmup` ms
 * first (not counted), then `windows` consecutive windows of `seconds` s each. Returns
 * {fps, windows, drawn, renders, seconds}: fps the best window's rate (the page's own; other
 * processes on the machine only ever slow it down), windows every window's rate, drawn,
 * renders and seconds the best window's counts.
 */
export async function replayFps(page, { warmup = 1000, seconds = 2.5, windows = 1 } = {}) {
  return page.evaluate(({ warmup, seconds, windows }) => new Promise((resolve, reject) => {
    const app = window.flexmbd;
    if (!app.paused) document.getElementById('play').click();
    const n = app.frames.length;
    if (n < 2) return reject(new Error(`replayFps: ${n} frames, need 2 or more`));
    let i = 0, last = app.shown, drawn = 0, t0 = null, r0 = 0;
    const start = performance.now(), done = [];
    function tick(now) {
      // A frame the page drew since the last tick (it draws the cursor's frame when told to).
      if (app.shown !== last) {
        last = app.shown;
        if (t0 !== null) ++drawn;
      }
      if (t0 !== null && performance.now() - t0 >= 1000 * seconds) {
        const s = (performance.now() - t0) / 1000;
        done.push({ fps: drawn / s, drawn, renders: app.viewer.renders - r0, seconds: s });
        t0 = null;
        if (done.length === windows) {
          const best = done.reduce((a, b) => (b.fps > a.fps ? b : a));
          return resolve({ ...best, windows: done.map((w) => w.fps) });
        }
      }
      if (t0 === null && now - start >= warmup) {
        t0 = performance.now();
        r0 = app.viewer.renders;
        drawn = 0;
      }
      i = (i + 1) % n;
      app.cursor = i;
      app.newFrame = true;
      requestAnimationFrame(tick);
    }
    requestAnimationFrame(tick);
  }), { warmup, seconds, windows });
}

// The render loop: draws the frame under the playback cursor (or the newest), keeps the time
// label and slider in step, and measures the page's render and frame rates (app.stats).
import { app, $ } from './app.js';

let fpsCount = 0, fpsSince = performance.now(), framesSince = 0;

function loop() {
  const viewer = app.viewer;
  const n = app.frames.length;
  const i = app.cursor < 0 ? n - 1 : Math.min(app.cursor, n - 1);
  if (i >= 0 && (app.newFrame || viewer.modeAnimation)) {
    const f = app.frames[i];
    viewer.setFrame(f.q, f.t);
    app.shown = f;
    // The label and slider are written only when they change (each write restyles the bar).
    const label = `t = ${f.t.toFixed(3)} s`, slider = $('slider'), max = String(Math.max(0, n - 1));
    if ($('time').textContent !== label) $('time').textContent = label;
    if (slider.max !== max) slider.max = max;
    if (app.cursor < 0 && slider.value !== String(i)) slider.value = String(i);
    app.newFrame = false;
    if (app.needFit) { viewer.fit(); app.needFit = false; }
  }
  viewer.render();
  ++fpsCount;
  const now = performance.now();
  if (now - fpsSince > 1000) {
    app.stats.fps = (1000 * fpsCount) / (now - fpsSince);
    app.stats.frameRate = (1000 * (app.stats.framesReceived - framesSince)) / (now - fpsSince);
    framesSince = app.stats.framesReceived;
    fpsCount = 0;
    fpsSince = now;
  }
  requestAnimationFrame(loop);
}

export function startRenderLoop() { requestAnimationFrame(loop); }

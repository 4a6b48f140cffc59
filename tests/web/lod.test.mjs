// Large meshes on the page (issue 19): frames drawn per second on replay of a finished run in
// the page tests' headless Chromium (software WebGL, SwiftShader), for the seed's 6.2 scene
// (3 ANCF cable elements), a 200- and a 2000-element cable and a 32x32 ANCF plate. The
// measurement is tests/web/fps.mjs; the rates are printed.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from '../../web/node_modules/playwright-core/index.mjs';
import { root, startServer } from './server.mjs';
import { addModel, cableModel, openFinishedRun, plateModel, replayFps } from './fps.mjs';

let server, browser, page;
const problems = [];
const artifacts = join(root, 'out/web');
const rates = {};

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
  console.log('frames drawn per second on replay (headless Chromium, SwiftShader):\n  ' +
              Object.entries(rates).map(([k, v]) => `${k}: ${v.fps.toFixed(1)} ` +
                                        `(${v.drawn} frames in ${v.seconds.toFixed(2)} s)`).join('\n  '));
  await browser?.close();
  await server?.stop();
});

for (const model of ['seed-flexible-cantilever', 'lod-cable-200', 'lod-cable-2000', 'lod-plate-32x32']) {
  test(`${model}: frames drawn per second on replay`, async () => {
    const frames = await openFinishedRun(page, server.url, model);
    const r = await replayFps(page, { warmup: 1000, seconds: 2.5 });
    rates[model] = r;
    await page.screenshot({ path: join(artifacts, `lod-${model}.png`) });
    assert.ok(r.drawn > 0, `${model}: no frame drawn in ${r.seconds} s (${frames} frames)`);
    assert.deepEqual(problems, []);
  });
}

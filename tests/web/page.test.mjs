// The page in real headless Chromium (Debian's /usr/bin/chromium through playwright-core)
// against a real `flexmbd serve`: it loads with no console errors, lists the models, draws a
// non-empty canvas, plays the seed scenes and receives frames, edits a value, saves, shows a
// validation error at its path for a bad value (the file untouched), reruns, and the plot
// updates. Screenshots go to out/web/ (test artifacts); the page's frame rates are printed.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
// The page's npm packages live in web/node_modules (scripts/build-web).
import { chromium } from '../../web/node_modules/playwright-core/index.mjs';
import { root, startServer } from './server.mjs';

let server, browser, page;
const problems = [];
const artifacts = join(root, 'out/web');

before(async () => {
  mkdirSync(artifacts, { recursive: true });
  server = await startServer();
  // A fresh profile (--user-data-dir) each run: playwright's persistent context takes it.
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
  await browser?.close();
  await server?.stop();
});

// Waits for a predicate on window.flexmbd (evaluated in the page).
async function until(fn, arg, timeout = 30000) {
  try {
    await page.waitForFunction(fn, arg, { timeout, polling: 50 });
  } catch (e) {
    const state = await page.evaluate(() => ({
      status: document.getElementById('status').textContent,
      errors: document.getElementById('errors').textContent,
      model: window.flexmbd.model, run: window.flexmbd.run, frames: window.flexmbd.frames.length,
      scene: window.flexmbd.scene?.bodies?.map((b) => b.formulation),
      plots: window.flexmbd.plots.map((p) => [p.column, p.series, p.points]),
    }));
    throw new Error(e.message + '\npage: ' + JSON.stringify(state));
  }
}

test('the page loads, lists the models and shows the default model at once', async () => {
  await page.goto(server.url);
  await until(() => window.flexmbd?.scene && window.flexmbd.frames.length > 5);
  const options = await page.$$eval('#model-select option', (os) => os.map((o) => o.value));
  for (const name of ['seed-modal-beam', 'seed-flexible-cantilever', 'pendulum', 'plate-pendulum'])
    assert.ok(options.includes(name), name + ' listed');
  assert.equal(await page.$eval('#model-select', (s) => s.value), 'seed-modal-beam');
  const legend = await page.$eval('#legend', (u) => u.textContent);
  assert.match(legend, /modal/);
  // The canvas shows something: a share of non-background pixels, in several colours.
  const px = await page.evaluate(() => window.flexmbd.viewer.pixelStats());
  assert.ok(px.drawn > 0.005, `drawn share ${px.drawn}`);
  assert.ok(px.colours > 5, `colours ${px.colours}`);
  assert.deepEqual(problems, []);
});

test('the seed scenes play, frames arrive, and the page keeps its frame rate', async () => {
  const rates = [];
  for (const name of ['seed-modal-beam', 'seed-flexible-cantilever', 'seed-modal-beam-ancf']) {
    // A new run: re-selecting the model shown (the first one) must not pass on the old run's
    // scene and status, whose stream has long ended.
    const previous = await page.evaluate(() => window.flexmbd.run);
    await page.selectOption('#model-select', name);
    await until(([n, r]) => window.flexmbd.model === n && window.flexmbd.run !== r &&
                            window.flexmbd.scene?.model === n &&
                            window.flexmbd.runStatus?.status === 'done', [name, previous]);
    // Replayed from t = 0 in real time.
    await page.click('#restart');
    await until(() => window.flexmbd.frames.length > 0);
    // Real time (the page's default): frames received and frames rendered over 0.8 s of
    // streaming (every seed scene runs for 1 s or more).
    const sample = () => page.evaluate(() => ({ frames: window.flexmbd.stats.framesReceived,
                                                renders: window.flexmbd.viewer.renders,
                                                at: performance.now(), t: window.flexmbd.shown?.t }));
    const a = await sample();
    await page.waitForTimeout(800);
    const b = await sample();
    const dt = (b.at - a.at) / 1000;
    assert.ok(b.frames > a.frames, `${name}: no frames arrived while streaming`);
    assert.ok(b.t > 0, `${name}: t = ${b.t}`);
    rates.push(`${name}: ${((b.renders - a.renders) / dt).toFixed(1)} rendered fps, ` +
               `${((b.frames - a.frames) / dt).toFixed(0)} frames/s received, t advanced ` +
               `${(b.t - a.t).toFixed(3)} s in ${dt.toFixed(3)} s`);
    const px = await page.evaluate(() => window.flexmbd.viewer.pixelStats());
    assert.ok(px.drawn > 0.002, `${name}: drawn share ${px.drawn}`);
    await page.screenshot({ path: join(artifacts, `${name}.png`) });
  }
  console.log('page while streaming (headless Chromium, SwiftShader):\n  ' + rates.join('\n  '));
  assert.deepEqual(problems, []);
});

test('a mechanism written without shapes shows every link apart (stick figures, nothing hidden)', async () => {
  // Andrews' squeezer (models/andrews-squeezer.json) has no shape keys: its seven links were
  // drawn as 2 cm grey balls at their centres of mass, on top of one another. Each is now a
  // stick figure to its joint points in a colour of its own (web/src/sticks.js). Reference:
  // every link must show at least 40 pixels of its own in the fitted view, the joint markers
  // drawn over them, and no two links share a colour.
  const previous = await page.evaluate(() => window.flexmbd.run);
  await page.selectOption('#model-select', 'andrews-squeezer');
  await until(([r]) => window.flexmbd.model === 'andrews-squeezer' && window.flexmbd.run !== r &&
                       window.flexmbd.scene?.model === 'andrews-squeezer' &&
                       window.flexmbd.runStatus?.status === 'done', [previous]);
  const links = await page.evaluate(() => window.flexmbd.scene.bodies
    .filter((b) => b.kind === 'rigid' && (!b.shape || b.shape.type === 'none')).map((b) => b.name));
  assert.equal(links.length, 7, links.join(', '));
  const seen = await page.evaluate((names) => {
    const v = window.flexmbd.viewer;
    const sticks = {};
    for (const d of v.drawables)
      if (names.includes(d.body.name)) d.object.traverse((o) => { if (o.name === 'stick') sticks[d.body.name] = (sticks[d.body.name] ?? 0) + 1; });
    return { pixels: names.map((n) => v.visiblePixels(n)), colours: v.bodyColours(), sticks };
  }, links);
  links.forEach((n, i) => {
    assert.ok(seen.pixels[i] >= 40, `${n}: ${seen.pixels[i]} pixels in view`);
    assert.ok((seen.sticks[n] ?? 0) >= 1, `${n}: no stick to a joint point`);
  });
  const colours = new Set(links.map((n) => seen.colours[n]));
  assert.equal(colours.size, links.length, JSON.stringify(seen.colours));
  // The legend's swatches show the links' own colours.
  const swatches = await page.$$eval('#legend .swatch', (s) => s.map((x) => getComputedStyle(x).backgroundColor));
  const hex = (rgb) => rgb.match(/\d+/g).slice(0, 3).reduce((a, x) => (a << 8) | Number(x), 0);
  assert.deepEqual(swatches.map(hex), links.map((n) => seen.colours[n]));
  console.log('andrews-squeezer, pixels in view per link: ' +
              links.map((n, i) => `${n} ${seen.pixels[i]}`).join(', '));
  await page.screenshot({ path: join(artifacts, 'andrews-squeezer.png') });
  assert.deepEqual(problems, []);
});

test('a value is edited, saved and rerun; a bad value is refused at its path; the plot updates', async () => {
  await page.selectOption('#model-select', 'pendulum');
  await until(() => window.flexmbd.scene?.model === 'pendulum' && window.flexmbd.plots.length > 0);
  const file = join(server.models, 'pendulum.json');
  const before = readFileSync(file, 'utf8');
  // A bad value: a negative mass. Not saved; the error names its path.
  const edit = (from, to) => page.evaluate(([a, b]) => {
    const ed = window.flexmbd.editor;
    const text = ed.state.doc.toString();
    ed.dispatch({ changes: { from: 0, to: text.length, insert: text.replace(a, b) } });
  }, [from, to]);
  await edit('"mass": 1.0', '"mass": -1.0');
  const firstRun = await page.evaluate(() => window.flexmbd.run);
  const logged = problems.length;
  await page.click('#run');
  await page.waitForSelector('#errors li');
  // Chromium logs the refused PUT (400) as a console error: that one is expected.
  await page.waitForTimeout(100);
  const refused = problems.splice(logged).filter((p) => !/status of 400/.test(p));
  problems.push(...refused);
  const errors = await page.$$eval('#errors li', (ls) => ls.map((l) => l.textContent));
  assert.ok(errors.some((e) => e.startsWith('bodies.ball.mass')), errors.join('; '));
  assert.equal(readFileSync(file, 'utf8'), before, 'the stored file is untouched');
  assert.equal(await page.evaluate(() => window.flexmbd.run), firstRun, 'no run started');
  // A good value: a shorter run. Saved, rerun, the plot gets its points.
  await edit('"mass": -1.0', '"mass": 2.0');
  await edit('"t_end": 5.0', '"t_end": 1.0');
  await page.click('#run');
  await until((r) => window.flexmbd.run !== r && window.flexmbd.runStatus?.status === 'done', firstRun);
  assert.equal(await page.$$eval('#errors li', (ls) => ls.length), 0);
  const saved = JSON.parse(readFileSync(file, 'utf8'));
  assert.equal(saved.bodies[0].mass, 2.0);
  assert.equal(saved.solver.t_end, 1.0);
  // The plot gets the new run's 101 rows, drawn with the earlier run (two series).
  await until(() => window.flexmbd.plots[0]?.series === 2 && window.flexmbd.result?.t?.length === 101);
  await page.screenshot({ path: join(artifacts, 'pendulum-edited.png') });
  assert.deepEqual(problems, []);
});

test('a beam switches formulation from the page and the runs compare in one plot', async () => {
  await page.selectOption('#model-select', 'seed-modal-beam');
  await until(() => window.flexmbd.scene?.model === 'seed-modal-beam');
  // The select offers exactly the server's beam formulations (GET /api/schema).
  const schema = await (await fetch(new URL("/api/schema", server.url))).json();
  const offered = await page.$$eval('#formulations select option', (os) => os.map((o) => o.value));
  assert.deepEqual(offered, schema.formulations.filter((f) => f.body_types.includes('beam')).map((f) => f.name));
  assert.ok(offered.includes('ancf-cable') && offered.includes('modal'));
  await page.selectOption('#formulations select', 'ancf-cable');
  await page.click('#run');
  await until(() => window.flexmbd.scene?.bodies?.[0]?.formulation === 'ancf-cable' &&
                    window.flexmbd.runStatus?.status === 'done', undefined, 60000);
  await until(() => window.flexmbd.plots[0]?.series === 2);
  const modes = await page.$eval('#modes', (d) => d.children.length);
  assert.equal(modes, 0, 'an ANCF cable has no modes to list');
  await page.screenshot({ path: join(artifacts, 'seed-modal-beam-as-cable.png') });
  assert.deepEqual(problems, []);
});

test('playback steps and scrubs through the frames, and a mode of a modal body animates', async () => {
  await page.selectOption('#model-select', 'seed-modal-beam');
  await until(() => window.flexmbd.scene?.bodies?.[0]?.formulation === 'ancf-cable' ||
                    window.flexmbd.scene?.model === 'seed-modal-beam');
  // Back to the stored modal formulation (the previous test saved it as a cable).
  await page.selectOption('#formulations select', 'modal');
  await page.click('#run');
  await until(() => window.flexmbd.scene?.bodies?.[0]?.formulation === 'modal' &&
                    window.flexmbd.runStatus?.status === 'done' && window.flexmbd.frames.length === 1001);
  await page.click('#play');  // pause
  assert.equal(await page.$eval('#play', (b) => b.textContent), 'Play');
  await page.$eval('#slider', (s) => { s.value = '100'; s.dispatchEvent(new Event('input')); });
  await until(() => window.flexmbd.shown?.index === 100);
  await page.click('#step');
  await until(() => window.flexmbd.shown?.index === 101);
  assert.ok(Math.abs((await page.evaluate(() => window.flexmbd.shown.t)) - 0.101) < 1e-9);
  // Deformation scale and colour change the picture of the same frame.
  const view = { clip: { x: 200, y: 40, width: 840, height: 560 } };
  const plain = await page.screenshot(view);
  await page.fill('#scale', '50');
  await page.dispatchEvent('#scale', 'change');
  await page.waitForTimeout(200);
  const scaled = await page.screenshot(view);
  assert.ok(!plain.equals(scaled), 'the deformation scale changes nothing');
  await page.check('#colour');
  await page.waitForTimeout(200);
  assert.ok(!scaled.equals(await page.screenshot(view)), 'colour by deformation changes nothing');
  await page.screenshot({ path: join(artifacts, 'seed-modal-beam-scaled-coloured.png') });
  await page.uncheck('#colour');
  await page.fill('#scale', '1');
  await page.dispatchEvent('#scale', 'change');
  // Modes: the list gives the kept frequencies; animating one moves the picture.
  const buttons = await page.$$eval('#modes button', (bs) => bs.map((b) => b.textContent));
  // The seed scene keeps 8 (4 fixed-interface + translational constraint modes, docs/model-format.md).
  assert.equal(buttons.length, 8, buttons.join("; "));
  assert.match(buttons[0], /mode 1: [0-9.]+ Hz/);
  await page.click('#modes button');
  const a = await page.screenshot({ clip: { x: 200, y: 40, width: 840, height: 560 } });
  await page.waitForTimeout(300);
  const b = await page.screenshot({ clip: { x: 200, y: 40, width: 840, height: 560 } });
  assert.ok(!a.equals(b), 'the animated mode does not move');
  await page.screenshot({ path: join(artifacts, 'seed-modal-beam-mode1.png') });
  assert.deepEqual(problems, []);
});

test('a trade-off is measured from the page: progress, the verdict and the work-precision plot', async () => {
  await page.selectOption('#model-select', 'seed-modal-beam');
  await until(() => window.flexmbd.scene?.model === 'seed-modal-beam');
  // The editor's model is measured (not saved): modal, whatever an earlier test stored.
  await page.selectOption('#formulations select', 'modal');
  await page.fill('#to-integrators', 'generalized-alpha,hht');
  await page.fill('#to-steps', '4e-3,2e-3');
  await page.fill('#to-formulations', 'beam=rigid,modal:4');
  await page.fill('#to-tolerance', '0.01');
  await page.click('#to-run');
  await until(() => window.flexmbd.tradeoff?.plotLoaded === true, undefined, 120000);
  const t = await page.evaluate(() => window.flexmbd.tradeoff);
  assert.equal(t.status, 'done');
  assert.equal(t.report.rows.length, 8);  // 2 formulations x 2 integrators x 2 steps
  // The rigid beam cannot bend: its mid-span error is of the order of the motion itself; the
  // modal rows are far better (against the model as given: modal, 4 fixed-interface modes).
  const rigid = t.report.rows.filter((r) => r.formulation.beam === 'rigid');
  const modal = t.report.rows.filter((r) => r.formulation.beam === 'modal:4');
  assert.ok(Math.min(...rigid.map((r) => r.error_rel)) > 0.5, JSON.stringify(rigid.map((r) => r.error_rel)));
  assert.ok(Math.max(...modal.map((r) => r.error_rel)) < 0.1, JSON.stringify(modal.map((r) => r.error_rel)));
  const verdict = await page.textContent('#to-verdict');
  assert.match(verdict, /beam: modal, 4 modes/);
  const size = await page.$eval('#to-plot', (img) => [img.naturalWidth, img.naturalHeight]);
  assert.ok(size[0] > 300 && size[1] > 200, 'the plot did not load: ' + size);
  await page.locator('#tradeoff-section').screenshot({ path: join(artifacts, 'tradeoff-seed-modal-beam.png') });
  assert.deepEqual(problems, []);
});

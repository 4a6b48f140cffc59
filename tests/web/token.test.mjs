// The page against a server with an access token (docs/server.md, "Access"; `serve --token`
// on loopback asks for it as a bind beyond loopback would): loaded from the printed address
// (?token=) it lists the models, starts the default model's run and receives its frames (the
// token on every REST call and on the stream); loaded without the token it says that it needs
// one; requests without it get 401.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from '../../web/node_modules/playwright-core/index.mjs';
import { startServer } from './server.mjs';

const token = 'c0ffee00c0ffee00c0ffee00c0ffee00';
let server, browser, page;
const problems = [];

before(async () => {
  server = await startServer(['--token', token]);
  browser = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), 'flexmbd-chromium-')), {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1000, height: 700 },
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--no-first-run', '--disable-quic'],
  });
  page = browser.pages()[0] ?? await browser.newPage();
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

// Timeouts are generous: on a loaded 2-core machine Chromium takes tens of seconds to load the
// 2 MB bundle.
test('from the address with its token the page lists the models and streams the default run', async () => {
  await page.goto(server.url + '?token=' + token, { timeout: 120000 });
  await page.waitForFunction(() => window.flexmbd?.scene && window.flexmbd.frames.length > 5,
                             null, { timeout: 120000, polling: 50 });
  const options = await page.$$eval('#model-select option', (os) => os.map((o) => o.value));
  assert.ok(options.includes('pendulum'));
  assert.equal(await page.evaluate(() => window.flexmbd.config.default_model), 'seed-modal-beam');
  assert.deepEqual(problems, []);
});

test('without the token the page says it needs one, and the API answers 401', async () => {
  await page.goto(server.url, { timeout: 120000 });
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('access token'),
                             null, { timeout: 120000, polling: 50 });
  assert.equal((await fetch(server.url + 'api/models')).status, 401);
  assert.equal((await fetch(server.url + 'api/models?token=' + token)).status, 200);
  assert.equal((await fetch(server.url + 'api/models', { headers: { Authorization: 'Bearer ' + token } })).status, 200);
  assert.equal((await fetch(server.url + 'index.html')).status, 200);  // static files need none
});

// A real `flexmbd serve` for the web tests: this checkout's build/flexmbd, a copy of models/
// in a temporary folder, free ports, the URL read from its first line; `extra` are more
// `serve` options (e.g. ['--token', T]).
import { spawn } from 'node:child_process';
import { cpSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const root = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
// The server every web test runs: the checkout's own build, never another one.
export const binary = join(root, 'build/flexmbd');

export async function startServer(extra = []) {
  const models = mkdtempSync(join(tmpdir(), 'flexmbd-web-'));
  cpSync(join(root, 'models'), models, { recursive: true });
  // Results in memory only: every test starts from no runs (docs/server.md, "Results folder").
  const child = spawn(binary, ['serve', '--port', '0', '--ws-port', '0', '--models', models,
                               '--web', join(root, 'web'), '--no-results', ...extra],
                      { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  const url = await new Promise((res, rej) => {
    const timer = setTimeout(() => rej(new Error('no URL from flexmbd serve: ' + out)), 20000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) { clearTimeout(timer); res(m[0]); }
    });
    child.stderr.on('data', (d) => { out += d; });
    child.on('exit', (code) => rej(new Error(`flexmbd serve exited (${code}): ${out}`)));
  });
  return {
    url, models, child,
    stop: () => new Promise((res) => {
      if (child.exitCode !== null) return res();
      child.on('exit', () => res());
      child.kill('SIGTERM');
    }),
  };
}

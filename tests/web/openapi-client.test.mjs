// A client generated from server/openapi.json (swagger-typescript-api, from npm, as
// docs/server.md "OpenAPI" shows) runs a model on a real server: it starts the run, polls
// its status until it is done and reads its rows. Reference: the same model run by
// `flexmbd run` on the command line, whose rows the client's must equal (same build, same
// model: the same numbers).
// Run: node --test tests/web/openapi-client.test.mjs
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { binary, root, startServer } from './server.mjs';

test('a client generated from the OpenAPI document runs a model', async () => {
  const out = mkdtempSync(join(tmpdir(), 'flexmbd-client-'));
  const gen = spawnSync(join(root, 'web/node_modules/.bin/swagger-typescript-api'),
                        ['generate', '-p', join(root, 'server/openapi.json'), '-o', out,
                         '-n', 'flexmbd.js', '--js'], { encoding: 'utf8' });
  assert.equal(gen.status, 0, gen.stdout + gen.stderr);
  writeFileSync(join(out, 'package.json'), '{"type": "module"}\n');  // the client is ESM
  const { Api } = await import(pathToFileURL(join(out, 'flexmbd.js')).href);

  const s = await startServer();
  try {
    const client = new Api({ baseUrl: s.url.replace(/\/$/, '') });
    const set = { 'solver.t_end': 0.5, 'solver.output_step': 0.05 };
    const started = await client.api.startRun({ model: 'double-pendulum', set });
    assert.equal(started.status, 202);
    const id = started.data.id;
    let run = started.data;
    for (let i = 0; i < 200 && !['done', 'failed', 'cancelled'].includes(run.status); ++i) {
      await new Promise((r) => setTimeout(r, 50));
      run = (await client.api.getRun(id)).data;
    }
    assert.equal(run.status, 'done', JSON.stringify(run));
    const result = (await client.api.getRunResult(id, {})).data;
    assert.equal(result.columns[0], 't');

    // The command line's rows of the same model and overrides.
    const model = join(s.models, 'double-pendulum.json');
    const cli = spawnSync(binary, ['run', model, '--quiet', '--set', 'solver.t_end=0.5',
                                   '--set', 'solver.output_step=0.05'], { encoding: 'utf8' });
    assert.equal(cli.status, 0, cli.stderr);
    const lines = cli.stdout.trim().split('\n');
    const header = lines[0].split(',');
    const rows = lines.slice(1).filter((l) => /^[-0-9.]/.test(l)).map((l) => l.split(',').map(Number));
    assert.deepEqual(result.columns, header);
    assert.equal(result.t.length, rows.length);
    assert.ok(rows.length >= 11, `${rows.length} rows`);
    header.forEach((c, j) => rows.forEach((r, i) => assert.equal(result[c][i], r[j], `${c} row ${i}`)));
  } finally {
    await s.stop();
  }
});

// The soak of `flexmbd serve` (issue 15, docs/server.md "Soak"): this checkout's build/flexmbd
// on loopback ports with a temporary copy of models/, for SECONDS (default 120): 16 WebSocket
// clients following runs (and live views cancelled early), concurrent model edits (valid and
// invalid), runs started and cancelled, batches started and read, and hostile requests
// (oversized, not UTF-8, bad paths, broken JSON, deep nesting, garbage stream commands). The
// server's resident memory is sampled every second. Asserted at the end: every answer had an
// expected status and, where JSON is expected, well-formed JSON; every model file is valid
// JSON and each edited model is its last valid version; the server is alive; the RSS peak of
// the last third is within 10 % + 20 MB of the second third's. Loopback only, bounded in time.
//   node tests/soak/soak.mjs [SECONDS]        (scripts/soak)
import { spawn } from 'node:child_process';
import { cpSync, mkdtempSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import net from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
// ws comes with the page's npm packages (scripts/build-web).
import WebSocket from '../../web/node_modules/ws/wrapper.mjs';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const seconds = Number(process.argv[2] ?? 120);
if (!(seconds >= 10)) throw new Error('soak: SECONDS must be a number >= 10');
const STREAM_CLIENTS = 16;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Counts per kind of request, and the first problems in full.
const stats = {};
const problems = [];
function count(kind, status) {
  const s = (stats[kind] ??= { n: 0, statuses: {} });
  ++s.n;
  s.statuses[status] = (s.statuses[status] ?? 0) + 1;
}
function problem(text) {
  problems.push(text);
  if (problems.length <= 20) console.error('soak: ' + text);
}

async function startServer(models) {
  const child = spawn(join(root, 'build/flexmbd'),
    ['serve', '--port', '0', '--ws-port', '0', '--models', models, '--web', join(root, 'web'),
     '--workers', '2'], { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  const url = await new Promise((res, rej) => {
    const timer = setTimeout(() => rej(new Error('no URL from flexmbd serve: ' + out)), 20000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+/);
      if (m) { clearTimeout(timer); res(m[0]); }
    });
    child.stderr.on('data', (d) => { out += d; });
    child.on('exit', (code) => rej(new Error(`flexmbd serve exited (${code}): ${out}`)));
  });
  return { child, url, port: Number(url.split(':')[2]) };
}

let server;
// One REST request: its status must be one of `expect`; JSON bodies must parse. Returns
// {status, body} (body parsed, or null), or null when there was no answer.
async function rest(kind, method, path, body, expect, { json = true } = {}) {
  let r, text;
  try {
    r = await fetch(server.url + path, {
      method, body, headers: body ? { 'Content-Type': 'application/json' } : {},
      signal: AbortSignal.timeout(60000),
    });
    text = await r.text();
  } catch (e) {
    count(kind, 'no answer');
    problem(`${kind}: ${method} ${path}: no answer (${e.cause?.code ?? e.message})`);
    return null;
  }
  count(kind, r.status);
  if (!expect.includes(r.status)) problem(`${kind}: ${method} ${path}: ${r.status} ${text.slice(0, 200)}`);
  let parsed = null;
  if (json) {
    try { parsed = JSON.parse(text); } catch {
      problem(`${kind}: ${method} ${path}: ${r.status} with a body that is not JSON: ${text.slice(0, 100)}`);
    }
  }
  return { status: r.status, body: parsed };
}

// A raw request on its own connection (for bytes fetch would not send): status and body, read
// up to its Content-Length. (The write side stays open: httplib does not answer a client that
// has half-closed its connection.)
function raw(bytes) {
  return new Promise((res) => {
    const sock = net.connect(server.port, '127.0.0.1');
    let data = Buffer.alloc(0);
    const finish = () => {
      sock.destroy();
      const text = data.toString('latin1');
      const at = text.indexOf('\r\n\r\n');
      res({ status: Number(text.slice(9, 12)) || 0, body: at < 0 ? '' : text.slice(at + 4) });
    };
    sock.setTimeout(60000, finish);
    sock.on('data', (d) => {
      data = Buffer.concat([data, d]);
      const text = data.toString('latin1');
      const at = text.indexOf('\r\n\r\n');
      const length = /content-length: (\d+)/i.exec(text.slice(0, at));
      if (at >= 0 && length && data.length >= at + 4 + Number(length[1])) finish();
    });
    sock.on('error', () => {});
    sock.on('close', finish);
    sock.write(bytes);
  });
}

async function hostileRaw(kind, bytes, expect) {
  const r = await raw(bytes);
  count(kind, r.status || 'no answer');
  if (!expect.includes(r.status)) return problem(`${kind}: ${r.status} ${r.body.slice(0, 200)}`);
  try { JSON.parse(r.body); } catch { problem(`${kind}: ${r.status} with a body that is not JSON: ${r.body.slice(0, 100)}`); }
}

// The pendulum with a description naming its version: what the editors write.
const pendulum = JSON.parse(readFileSync(join(root, 'models/pendulum.json'), 'utf8'));
const version = (v) => JSON.stringify({ ...pendulum, description: `soak version ${v}` }, null, 1);

// Editor k: versions of its own model, every fourth write invalid (refused, file untouched),
// each read back: it parses and is the last valid version.
const lastValid = {};
async function editor(k, until) {
  const name = `soak-edit-${k}`;
  for (let v = 0; Date.now() < until; ++v) {
    if (v % 4 === 3) {
      const bad = { ...pendulum, bodies: [{ ...pendulum.bodies[0], mass: -v }] };
      await rest('edit (invalid)', 'PUT', '/api/models/' + name, JSON.stringify(bad), [400]);
    } else {
      const r = await rest('edit', 'PUT', '/api/models/' + name, version(`${k}.${v}`), [200, 201]);
      if (r && r.status < 300) lastValid[name] = `soak version ${k}.${v}`;
    }
    const back = await rest('read back', 'GET', '/api/models/' + name, null, lastValid[name] ? [200] : [404]);
    if (back?.status === 200 && back.body?.description !== lastValid[name])
      problem(`read back ${name}: '${back.body?.description}', not '${lastValid[name]}'`);
    await sleep(20);
  }
}

// Runs of the pendulum: one in three cancelled at once; status and result read.
const recentRuns = [];
async function runner(until) {
  for (let i = 0; Date.now() < until; ++i) {
    const t_end = i % 3 === 0 ? 3.0 : 0.3;
    const r = await rest('run start', 'POST', '/api/runs',
      JSON.stringify({ model: 'pendulum', set: { 'solver.t_end': t_end } }), [202, 429]);
    if (r?.status !== 202) { await sleep(100); continue; }
    const id = r.body.id;
    if (i % 3 === 0) {
      await rest('run cancel', 'DELETE', '/api/runs/' + id, null, [200]);
    } else {
      recentRuns.push(id);
      if (recentRuns.length > 32) recentRuns.shift();
    }
    await rest('run status', 'GET', '/api/runs/' + id, null, [200]);
    await rest('run result', 'GET', `/api/runs/${id}/result`, null, [200]);
    if (i % 10 === 0) await rest('run list', 'GET', '/api/runs', null, [200]);
    await sleep(30);
  }
}

// Batches: a sweep of three pendulum lengths' t_end, read until done.
async function batcher(until) {
  for (let i = 0; Date.now() < until; ++i) {
    const r = await rest('batch start', 'POST', '/api/batch', JSON.stringify({
      model: 'pendulum', sweep: { 'solver.t_end': [0.1, 0.2, 0.3 + (i % 5) * 0.01] } }), [202, 429]);
    if (r?.status !== 202) { await sleep(200); continue; }
    for (let k = 0; k < 200 && Date.now() < until + 30000; ++k) {
      const b = await rest('batch read', 'GET', '/api/batch/' + r.body.id, null, [200]);
      if (!b || b.body?.status === 'done') break;
      await sleep(50);
    }
    await rest('batch csv', 'GET', `/api/batch/${r.body.id}?format=csv`, null, [200], { json: false });
  }
}

// Hostile requests, one kind after another.
async function hostile(until) {
  const kinds = [
    () => hostileRaw('hostile: oversized', Buffer.concat([Buffer.from('PUT /api/models/huge HTTP/1.1\r\n' +
      'Host: x\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: 9000000\r\n\r\n'),
      Buffer.alloc(9000000, 32)]), [413]),
    () => rest('hostile: not UTF-8', 'PUT', '/api/models/soak-bad',
      Buffer.concat([Buffer.from('{"name": "'), Buffer.from([0xff, 0xfe, 0xc3]), Buffer.from('"}')]), [400]),
    () => rest('hostile: bad path', 'GET', '/api/models/..%2F..%2Fetc%2Fpasswd', null, [400, 404]),
    () => rest('hostile: bad path', 'PUT', '/api/models/.hidden', version('x'), [400]),
    () => rest('hostile: bad path', 'DELETE', '/api/nothing/here', null, [404]),
    () => rest('hostile: broken JSON', 'POST', '/api/runs', '{"model": "pendulum", ', [400]),
    () => rest('hostile: deep nesting', 'PUT', '/api/models/soak-deep', '['.repeat(5000) + ']'.repeat(5000), [400]),
    () => rest('hostile: unknown run', 'GET', '/api/runs/r999999999', null, [404]),
    () => rest('hostile: huge sweep', 'POST', '/api/batch', JSON.stringify({
      model: 'pendulum', sweep: { 'solver.t_end': Array.from({ length: 5000 }, (_, i) => 0.1 + i) } }), [400]),
    () => hostileRaw('hostile: bad request line', 'BLAH\r\n\r\n', [400]),
  ];
  for (let i = 0; Date.now() < until; ++i) {
    await kinds[i % kinds.length]();
    await sleep(25);
  }
}

// Stream client c: follows a recent run to its end (scene first, then frames), or watches a
// live run of a stored model and leaves early (which cancels it); garbage commands mixed in.
let ws_port = 0;
const streams = { sessions: 0, frames: 0, ends: 0, refused: {}, errors: 0 };
function session(c, i) {
  const live = i % 4 === 3 || !recentRuns.length;
  const query = live ? 'model=pendulum' : 'run=' + recentRuns[(c + i) % recentRuns.length];
  return new Promise((res) => {
    const ws = new WebSocket(`ws://127.0.0.1:${ws_port}/stream?speed=max&${query}`);
    let texts = 0, frames = 0, over = false;
    const done = (ok) => { over = true; clearTimeout(timer); try { ws.terminate(); } catch {} res(ok); };
    const timer = setTimeout(() => { problem(`stream ${c}: ${query}: no end in 60 s`); done(false); }, 60000);
    ws.on('unexpected-response', (req, r) => {
      let body = '';
      r.on('data', (d) => { body += d; });
      r.on('end', () => {
        streams.refused[r.statusCode] = (streams.refused[r.statusCode] ?? 0) + 1;
        // 404: a run forgotten meanwhile (finished runs are kept oldest-first, live views too).
        const expected = live ? [429, 503] : [404, 429, 503];
        if (!expected.includes(r.statusCode)) problem(`stream ${c}: ${query}: refused ${r.statusCode} ${body}`);
        try { JSON.parse(body); } catch { problem(`stream ${c}: refusal body not JSON: ${body}`); }
        done(true);
      });
    });
    ws.on('error', (e) => {
      if (over) return;  // terminate() while connecting reports an error: ours
      ++streams.errors;
      problem(`stream ${c}: ${query}: ${e.message}`);
      done(false);
    });
    ws.on('message', (data, binary) => {
      if (binary) {
        ++frames;
        ++streams.frames;
        if (!texts) problem(`stream ${c}: a frame before the scene`);
        if (live && frames === 20) done(true);
        return;
      }
      let m;
      try { m = JSON.parse(data.toString()); } catch { problem(`stream ${c}: text not JSON`); return; }
      if (++texts === 1) {
        if (m.type !== 'scene') problem(`stream ${c}: first message ${m.type}, not the scene`);
        ws.send('{garbage');
        ws.send(JSON.stringify({ cmd: 'warp' }));
        ws.send(JSON.stringify({ cmd: 'status' }));
      } else if (m.type === 'end') {
        ++streams.ends;
        done(true);
      } else if (!['error', 'status', 'dropped'].includes(m.type)) {
        problem(`stream ${c}: unexpected message ${m.type}`);
      }
    });
    ++streams.sessions;
  });
}
async function streamClient(c, until) {
  for (let i = 0; Date.now() < until; ++i) await session(c, i);
}

function rssMb(pid) {
  const m = readFileSync(`/proc/${pid}/status`, 'utf8').match(/VmRSS:\s+(\d+) kB/);
  return m ? Number(m[1]) / 1024 : NaN;
}

async function main() {
  // The models in a folder of their own, so that the server's default results folder (next
  // to it) is the soak's too and goes with it (a shared /tmp/results grew to 80k files).
  const base = mkdtempSync(join(tmpdir(), 'flexmbd-soak-'));
  const models = join(base, 'models');
  cpSync(join(root, 'models'), models, { recursive: true });
  const started = Date.now();
  server = await startServer(models);
  const config = await (await fetch(server.url + '/api/config')).json();
  ws_port = config.ws_port;
  const pid = server.child.pid;
  const samples = [];
  const sampler = setInterval(() => samples.push(rssMb(pid)), 1000);
  samples.push(rssMb(pid));
  const until = Date.now() + seconds * 1000;
  console.log(`soak: ${server.url}, ${STREAM_CLIENTS} stream clients, ${seconds} s`);
  const tasks = [runner(until), batcher(until), hostile(until), editor(0, until), editor(1, until),
    editor(2, until)];
  for (let c = 0; c < STREAM_CLIENTS; ++c) tasks.push(streamClient(c, until));
  await Promise.all(tasks);
  clearInterval(sampler);
  const duration = (Date.now() - until) / 1000 + seconds;

  // The checks.
  const checks = [];
  const check = (name, ok, detail) => {
    checks.push(ok);
    console.log(`soak: ${ok ? 'ok' : 'FAILED'}: ${name}${detail ? ' (' + detail + ')' : ''}`);
  };
  const requests = Object.values(stats).reduce((a, s) => a + s.n, 0);
  check('every answer expected and well-formed', problems.length === 0,
    `${requests} requests, ${problems.length} problems`);
  const broken = [];
  for (const f of readdirSync(models).filter((f) => f.endsWith('.json'))) {
    try { JSON.parse(readFileSync(join(models, f), 'utf8')); } catch { broken.push(f); }
  }
  const stale = Object.entries(lastValid).filter(([n, d]) =>
    JSON.parse(readFileSync(join(models, n + '.json'), 'utf8')).description !== d).map(([n]) => n);
  check('every model file intact', !broken.length && !stale.length,
    [...broken.map((f) => f + ' not JSON'), ...stale.map((n) => n + ' not its last valid version')].join(', '));
  const alive = server.child.exitCode === null && (await fetch(server.url + '/api/config')).status === 200;
  check('the server is alive', alive);
  check('stream sessions ended', streams.ends > 0 && streams.errors === 0,
    `${streams.sessions} sessions, ${streams.ends} ended, ${streams.frames} frames`);
  const third = Math.floor(samples.length / 3);
  const peak = (a) => Math.max(...a);
  const warm = peak(samples.slice(third, 2 * third)), last = peak(samples.slice(2 * third));
  check('no memory growth after warm-up', last <= warm * 1.1 + 20,
    `RSS peak ${last.toFixed(1)} MB in the last third, ${warm.toFixed(1)} MB in the second; bound ${(warm * 1.1 + 20).toFixed(1)} MB`);

  console.log(`soak: summary: ${STREAM_CLIENTS} stream clients, ${duration.toFixed(0)} s, ${requests} REST requests; ` +
    `RSS ${samples[0].toFixed(1)} MB at start, ${warm.toFixed(1)} MB after warm-up (peak of the second third), ` +
    `${last.toFixed(1)} MB peak of the last third, ${samples.at(-1).toFixed(1)} MB at the end`);
  for (const [kind, s] of Object.entries(stats))
    console.log(`soak:   ${kind}: ${s.n} (${Object.entries(s.statuses).map(([k, v]) => `${k}: ${v}`).join(', ')})`);
  console.log(`soak:   streams: ${streams.sessions} sessions, ${streams.frames} frames, ${streams.ends} ends, ` +
    `refused at the handshake: ${JSON.stringify(streams.refused)}`);

  // SIGTERM: the server ends.
  const t0 = Date.now();
  await new Promise((res) => { server.child.on('exit', res); server.child.kill('SIGTERM'); });
  console.log(`soak: the server stopped ${((Date.now() - t0) / 1000).toFixed(2)} s after SIGTERM; ` +
    `${((Date.now() - started) / 1000).toFixed(0)} s in all`);
  rmSync(base, { recursive: true, force: true });
  const failed = checks.filter((c) => !c).length;
  console.log(`soak: ${checks.length - failed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}

main().catch((e) => {
  console.error('soak: ' + (e.stack ?? e));
  server?.child.kill('SIGKILL');
  process.exit(1);
});

// web/src/shapes.js: the page's shape functions.
// 1. Unit checks: Hermite reproduces a cubic curve, Adini a field of its 12-term space, the
//    linear/bilinear directors linear fields, the quaternion a known rotation, and frames
//    decode as docs/streaming.md lays them out.
// 2. End to end against the core ("the same points from both"): a model with an ANCF cable,
//    an ANCF beam, an ANCF plate and a modal beam runs on a real `flexmbd serve`; the positions
//    shapes.js rebuilds from the streamed float32 frames match the core's position sensors at
//    the same t.
//
// Run: node --test tests/web/shapes.test.mjs   (the server is this checkout's build/flexmbd:
// build it first).
import { test, before, after, describe } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import { createInterface } from 'node:readline';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import * as shapes from '../../web/src/shapes.js';
import { binary } from './server.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
// ws lives in web/node_modules (not on this file's resolution path).
const WebSocket = createRequire(path.join(root, 'web', 'package.json'))('ws');

const near = (a, b, tol, what) => {
  for (let i = 0; i < 3; ++i)
    assert.ok(Math.abs(a[i] - b[i]) <= tol,
              `${what}: [${Array.from(a)}] vs [${Array.from(b)}] (component ${i}, |d| = ` +
                `${Math.abs(a[i] - b[i]).toExponential(2)} > ${tol})`);
};
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

// ---------------------------------------------------------------------------------------------
// 1. Unit checks

describe('frames', () => {
  test('decodeFrame reads u32 kind, u32 index, f64 t, f32 q (little-endian), from a view too', () => {
    const q = [1.5, -2.25, 0.001953125, 7]; // exact in float32
    const bytes = new Uint8Array(8 + 16 + 4 * q.length); // framed at offset 8 in a larger buffer
    const view = new DataView(bytes.buffer, 8);
    view.setUint32(0, 1, true);
    view.setUint32(4, 42, true);
    view.setFloat64(8, 0.125, true);
    q.forEach((x, i) => view.setFloat32(16 + 4 * i, x, true));
    const f = shapes.decodeFrame(bytes.subarray(8));
    assert.equal(f.kind, 1);
    assert.equal(f.index, 42);
    assert.equal(f.t, 0.125);
    assert.ok(f.q instanceof Float32Array);
    assert.deepEqual(Array.from(f.q), q);
    const g = shapes.decodeFrame(bytes.buffer.slice(8));
    assert.deepEqual(Array.from(g.q), q);
    assert.throws(() => shapes.decodeFrame(new ArrayBuffer(18)));
  });
});

describe('quaternions', () => {
  test('a quarter turn about z takes x to y (row-major matrix)', () => {
    const c = Math.SQRT1_2;
    const R = shapes.quatToMatrix(c, 0, 0, c);
    const expected = [0, -1, 0, 1, 0, 0, 0, 0, 1];
    R.forEach((x, i) => assert.ok(Math.abs(x - expected[i]) < 1e-15, `R[${i}] = ${x}`));
    near(shapes.rotate(R, [1, 0, 0]), [0, 1, 0], 1e-15, 'R x');
    near(shapes.rotateTransposed(R, [0, 1, 0]), [1, 0, 0], 1e-15, 'R^T y');
  });

  test('a general rotation matches Rodrigues, and a non-unit quaternion is normalized', () => {
    const axis = [1, -2, 0.5], n = Math.hypot(...axis), k = axis.map((x) => x / n);
    const angle = 2.1, s = Math.sin(angle / 2);
    const R = shapes.quatToMatrix(Math.cos(angle / 2), s * k[0], s * k[1], s * k[2]);
    const v = [0.3, 0.7, -1.1];
    // Rodrigues: v cos + (k x v) sin + k (k . v)(1 - cos)
    const kv = [k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]];
    const kd = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    const r = v.map((x, i) => x * Math.cos(angle) + kv[i] * Math.sin(angle) +
                              k[i] * kd * (1 - Math.cos(angle)));
    near(shapes.rotate(R, v), r, 1e-14, 'R v');
    const R2 = shapes.quatToMatrix(3 * Math.cos(angle / 2), 3 * s * k[0], 3 * s * k[1], 3 * s * k[2]);
    R2.forEach((x, i) => assert.ok(Math.abs(x - R[i]) < 1e-14));
    near(shapes.rotateByQuaternion(Math.cos(angle / 2), s * k[0], s * k[1], s * k[2], v), r, 1e-14,
         'rotateByQuaternion');
  });

  test('rigidPoint and modalPoint: r + R(p) (u0 + sum_k phi_k a_k)', () => {
    const c = Math.SQRT1_2;
    // q: [junk, r(3), p(4), a(2)]
    const q = [9, 1, 2, 3, c, 0, 0, c, 0.5, -2];
    const body = {
      name: 'm', formulation: 'modal', drawing: 'modal-mesh', pose: { position: 1, quaternion: 4 },
      modal_coordinates: 8,
      nodes: [[0, 0, 0], [1, 0, 0]],
      phi: [[0, 0, 0, 0, 0, 0.2], [0, 0, 0, 0.01, 0, 0.05]],
    };
    // node 1: u = (1 - 0.02, 0, 0.1 - 0.1) -> rotated about z: (0, 0.98, 0)
    near(shapes.modalPoint(body, q, 1), [1, 2.98, 3], 1e-15, 'modal node 1');
    near(shapes.modalPoint(body, q, 0), [1, 2, 3], 1e-15, 'modal node 0');
    const rigid = { ...body, formulation: 'rigid', drawing: 'pose' };
    near(shapes.rigidPoint(rigid, q, [0, 0, 2]), [1, 2, 5], 1e-15,
         'rigid point');
  });
});

// A cubic space curve x -> r(x) and its derivative.
const cubic = (x) => [0.2 + 0.9 * x - 0.3 * x * x + 0.25 * x ** 3, -0.1 + 0.4 * x * x - 0.6 * x ** 3,
                      1.5 - 0.2 * x + 0.7 * x ** 3];
const cubicX = (x) => [0.9 - 0.6 * x + 0.75 * x * x, 0.8 * x - 1.8 * x * x, -0.2 + 2.1 * x * x];
// Linear fields for the beam's directors.
const linY = (x) => [0.1 * x, 1 - 0.3 * x, 0.2 + x];
const linZ = (x) => [-0.5 + 2 * x, 0.05 * x, 1];

describe('cubic Hermite (ANCF cable and beam)', () => {
  // 3 elements of 0.4 m, coordinates at offset 5 of q.
  const ne = 3, L = 0.4, offset = 5;
  const curve = (per) => {
    const q = new Float64Array(offset + per * (ne + 1) + 4).fill(NaN);
    for (let k = 0; k <= ne; ++k) {
      const x = k * L, o = offset + per * k;
      q.set(cubic(x), o);
      q.set(cubicX(x), o + 3);
      if (per === 12) {
        q.set(linY(x), o + 6);
        q.set(linZ(x), o + 9);
      }
    }
    const body = {
      name: per === 6 ? 'cable' : 'beam', formulation: per === 6 ? 'ancf-cable' : 'ancf-beam',
      drawing: 'hermite-curve', node_layout: per === 6 ? 'r,r_x' : 'r,r_x,r_y,r_z',
      offset, size: per * (ne + 1), nodes: ne + 1, coordinates_per_node: per, element_length: L,
    };
    return { q, body };
  };
  const stations = [0, 0.05, 0.2, 1 / 3, 0.37, 0.5, 0.61, 2 / 3, 0.83, 0.999, 1];

  test('the cable reproduces a cubic curve and its tangent exactly', () => {
    const { q, body } = curve(6);
    for (const s of stations) {
      const p = shapes.cablePoint(body, q, s);
      near(p.position, cubic(s * ne * L), 1e-14, `r(s = ${s})`);
      near(p.tangent, cubicX(s * ne * L), 1e-13, `r_x(s = ${s})`);
    }
  });

  test('the beam reproduces a cubic centreline and linear directors exactly', () => {
    const { q, body } = curve(12);
    for (const s of stations) {
      const p = shapes.beamPoint(body, q, s);
      const x = s * ne * L;
      near(p.position, cubic(x), 1e-14, `r(s = ${s})`);
      near(p.tangent, cubicX(x), 1e-13, `r_x(s = ${s})`);
      near(p.ry, linY(x), 1e-14, `r_y(s = ${s})`);
      near(p.rz, linZ(x), 1e-14, `r_z(s = ${s})`);
    }
    const frames = shapes.sampleCurveFrames(body, q, 4);
    assert.equal(frames.count, 13);
    near(frames.rz.subarray(15, 18), linZ(5 * L / 4), 1e-6, 'sampled r_z');
  });

  test('element choice mirrors the core: min(floor(s ne), ne - 1)', () => {
    const { body } = curve(6);
    assert.deepEqual(shapes.curveElement(body, 0), { element: 0, xi: 0 });
    assert.deepEqual(shapes.curveElement(body, 1 / 3), { element: 1, xi: 0 });
    assert.deepEqual(shapes.curveElement(body, 1), { element: 2, xi: 1 });
    const e = shapes.curveElement(body, 0.37);
    assert.equal(e.element, 1);
    assert.ok(Math.abs(e.xi - 0.11) < 1e-12);
  });

  test('sampleCurve gives ne * spe + 1 points on the curve, the nodes included', () => {
    const { q, body } = curve(6);
    const pts = shapes.sampleCurve(body, q, 5);
    assert.equal(pts.length, 3 * 16);
    for (let i = 0; i <= 15; ++i)
      near(pts.subarray(3 * i, 3 * i + 3), cubic((i / 15) * ne * L), 1e-6, `sample ${i}`);
  });
});

// A field of the Adini rectangle's space (complete cubic + x^3 y + x y^3) per component, on
// metric plate coordinates (x along u, y along v), and its gradients.
const C = [
  [0.1, 1, 0.05, 0.3, -0.2, 0.1, 0.4, -0.3, 0.2, 0.15, 0.5, -0.6],
  [2, -0.1, 1, 0.2, 0.35, -0.25, -0.1, 0.6, 0.05, -0.4, -0.3, 0.2],
  [-0.3, 0.2, -0.1, 0.7, 0.1, 0.45, 0.3, 0.2, -0.5, 0.25, 0.9, 0.35],
];
const monomials = (x, y) => [1, x, y, x * x, x * y, y * y, x ** 3, x * x * y, x * y * y, y ** 3,
                             x ** 3 * y, x * y ** 3];
const monoX = (x, y) => [0, 1, 0, 2 * x, y, 0, 3 * x * x, 2 * x * y, y * y, 0, 3 * x * x * y, y ** 3];
const monoY = (x, y) => [0, 0, 1, 0, x, 2 * y, 0, x * x, 2 * x * y, 3 * y * y, x ** 3, 3 * x * y * y];
const field = (m) => (x, y) => C.map((c) => c.reduce((s, ci, i) => s + ci * m(x, y)[i], 0));
const adiniR = field(monomials), adiniRx = field(monoX), adiniRy = field(monoY);
const bilin = (x, y) => [0.1 + x - 0.5 * x * y, 0.2 * y, 1 + 0.3 * x + 0.1 * y + 0.7 * x * y];

describe('Adini rectangle (ANCF plate)', () => {
  // 2 x 3 elements of 0.3 m x 0.2 m, coordinates at offset 7 of q.
  const nu = 2, nv = 3, du = 0.3, dv = 0.2, offset = 7;
  const plate = (r, rx, ry) => {
    const q = new Float64Array(offset + 12 * (nu + 1) * (nv + 1)).fill(NaN);
    for (let j = 0; j <= nv; ++j)
      for (let i = 0; i <= nu; ++i) {
        const x = i * du, y = j * dv, o = offset + 12 * (j * (nu + 1) + i);
        q.set(r(x, y), o);
        q.set(rx(x, y), o + 3);
        q.set(ry(x, y), o + 6);
        q.set(bilin(x, y), o + 9);
      }
    const body = {
      name: 'plate', formulation: 'ancf-plate', drawing: 'adini-surface', offset,
      size: 12 * (nu + 1) * (nv + 1),
      grid: [nu + 1, nv + 1], coordinates_per_node: 12, element_size: [du, dv],
    };
    return { q, body };
  };
  const points = [[0, 0], [0.3, 0.7], [0.5, 0.5], [1, 1], [0.25, 0.9], [0.83, 0.12], [0.5, 1 / 3],
                  [0.07, 0.61]];

  test('reproduces a complete cubic + x^3 y + x y^3 field, its gradients, a bilinear director', () => {
    const { q, body } = plate(adiniR, adiniRx, adiniRy);
    for (const [u, v] of points) {
      const x = u * nu * du, y = v * nv * dv;
      const p = shapes.platePoint(body, q, u, v);
      near(p.position, adiniR(x, y), 1e-14, `r(${u}, ${v})`);
      near(p.rx, adiniRx(x, y), 1e-13, `r_x(${u}, ${v})`);
      near(p.ry, adiniRy(x, y), 1e-13, `r_y(${u}, ${v})`);
      near(p.rz, bilin(x, y), 1e-14, `r_z(${u}, ${v})`);
    }
  });

  test('does not reproduce x^2 y^2 (outside the Adini space): the check above is sharp', () => {
    const f = (x, y) => [0, 0, x * x * y * y];
    const fx = (x, y) => [0, 0, 2 * x * y * y], fy = (x, y) => [0, 0, 2 * x * x * y];
    const { q, body } = plate(f, fx, fy);
    const p = shapes.platePoint(body, q, 0.3, 0.7);
    const x = 0.3 * nu * du, y = 0.7 * nv * dv;
    assert.ok(Math.abs(p.position[2] - f(x, y)[2]) > 1e-6);
  });

  test('element and local coordinates mirror the core (boundary points go to the next element)', () => {
    const { body } = plate(adiniR, adiniRx, adiniRy);
    assert.deepEqual(shapes.plateElement(body, 0.5, 0), { ie: 1, je: 0, xi: -1, eta: -1 });
    assert.deepEqual(shapes.plateElement(body, 1, 1), { ie: 1, je: 2, xi: 1, eta: 1 });
    const e = shapes.plateElement(body, 0.3, 0.7);
    assert.equal(e.ie, 0);
    assert.equal(e.je, 2);
    assert.ok(Math.abs(e.xi - 0.2) < 1e-12 && Math.abs(e.eta + 0.8) < 1e-12);
  });

  test('sampleSurface gives a (nu spe + 1) x (nv spe + 1) grid, u fastest', () => {
    const { q, body } = plate(adiniR, adiniRx, adiniRy);
    const g = shapes.sampleSurface(body, q, 3, { normals: true });
    assert.equal(g.nu, 7);
    assert.equal(g.nv, 10);
    assert.equal(g.positions.length, 3 * 70);
    for (const [i, j] of [[0, 0], [4, 5], [6, 9], [2, 7]]) {
      const x = (i / 6) * nu * du, y = (j / 9) * nv * dv, k = 3 * (j * g.nu + i);
      near(g.positions.subarray(k, k + 3), adiniR(x, y), 1e-6, `sample (${i}, ${j})`);
      near(g.directors.subarray(k, k + 3), bilin(x, y), 1e-6, `director (${i}, ${j})`);
    }
  });
});

// ---------------------------------------------------------------------------------------------
// 2. Against the core, end to end

const S_CURVE = [0.1, 0.37, 0.5, 0.83, 1.0];
const UV = [[0.3, 0.7], [0.5, 0.5], [1, 1], [0.25, 0.9]];
const S_MODAL = [0.5, 1.0]; // FE nodes of the 10-element mode model (points between are the
                            // FE shape functions' business, not the display nodes')
const CABLE = { from: [0, 0, 0], to: [1, 0, 0] };
const BEAM = { from: [0, 0.5, 0], to: [0.8, 1.0, 0.1] };
const MODAL = { from: [0, -1, 0], to: [1, -1, 0] };

const material = (E) => ({ density: 1000, youngs_modulus: E, poisson_ratio: 0.3 });
const model = {
  name: 'shapes-check',
  description: 'tests/web/shapes.test.mjs: shapes.js against the core',
  gravity: [0, 0, -9.81],
  bodies: [
    { name: 'cable', type: 'beam', ...CABLE, section: { shape: 'circle', diameter: 0.01 },
      material: material(1e8), formulation: { type: 'ancf-cable', elements: 3 } },
    { name: 'beam', type: 'beam', ...BEAM, up: [0, 0, 1],
      section: { shape: 'rectangle', width: 0.03, height: 0.02 },
      material: material(1e8), formulation: { type: 'ancf-beam', elements: 3 } },
    { name: 'plate', type: 'plate', origin: [0, 2, 0], u: [0.4, 0, 0], v: [0, 0.3, 0],
      thickness: 0.005, material: material(1e9),
      formulation: { type: 'ancf-plate', elements: [2, 2] } },
    { name: 'modal', type: 'beam', ...MODAL, up: [0, 0, 1],
      section: { shape: 'rectangle', width: 0.03, height: 0.02 }, material: material(1e8),
      formulation: { type: 'modal', modes: 3, fe_elements: 10, mode_set: 'craig-bampton' } },
  ],
  joints: [
    { name: 'cable_pin', type: 'spherical', a: { body: 'cable', s: 0 }, b: { body: 'ground' } },
    { name: 'beam_clamp', type: 'fixed', a: { body: 'beam', s: 0 }, b: { body: 'ground' } },
    { name: 'plate_pin', type: 'spherical', a: { body: 'plate', uv: [0, 0] }, b: { body: 'ground' } },
    { name: 'modal_clamp', type: 'fixed', a: { body: 'modal', s: 0 }, b: { body: 'ground' } },
  ],
  sensors: [
    ...S_CURVE.map((s, i) => ({ name: `cable${i}`, type: 'position', at: { body: 'cable', s } })),
    ...S_CURVE.map((s, i) => ({ name: `beam${i}`, type: 'position', at: { body: 'beam', s } })),
    ...UV.map((uv, i) => ({ name: `plate${i}`, type: 'position', at: { body: 'plate', uv } })),
    ...S_MODAL.map((s, i) => ({ name: `modal${i}`, type: 'position', at: { body: 'modal', s } })),
  ],
  solver: { t_end: 0.2, integrator: 'hht', step: 1e-3, output_step: 0.01 },
};

// Starts `flexmbd serve` on free ports; resolves with {http, ws} once it prints its URL line.
function startServer(binary, modelsDir) {
  return new Promise((resolve, reject) => {
    const child = spawn(binary, ['serve', '--port', '0', '--ws-port', '0', '--models', modelsDir,
                                 '--web', path.join(root, 'web'), '--no-results'],
                        { stdio: ['ignore', 'pipe', 'pipe'] });
    let stderr = '';
    child.stderr.on('data', (d) => { stderr += d; });
    const timer = setTimeout(() => reject(new Error(`no URL line from ${binary} in 20 s: ${stderr}`)),
                             20000);
    child.on('error', (e) => { clearTimeout(timer); reject(e); });
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`${binary} serve exited (${code}) before its URL line: ${stderr}`));
    });
    const lines = createInterface({ input: child.stdout });
    lines.once('line', (line) => {
      clearTimeout(timer);
      const m = /^flexmbd serve: (http:\/\/[^/]+)\/ .*stream: (ws:\/\/[^/]+\/stream)/.exec(line);
      if (!m) reject(new Error(`unexpected first line: ${line}`));
      else resolve({ child, http: m[1], ws: m[2] });
      lines.on('line', () => {}); // keep draining stdout
    });
    // The caller needs the child even when startup fails, to kill it.
    startServer.last = child;
  });
}

function stopServer(child) {
  if (!child || child.exitCode !== null || child.signalCode !== null) return Promise.resolve();
  return new Promise((resolve) => {
    const kill = setTimeout(() => child.kill('SIGKILL'), 5000);
    child.once('exit', () => { clearTimeout(kill); resolve(); });
    child.kill('SIGTERM');
  });
}

async function json(url, init) {
  const res = await fetch(url, init);
  const body = await res.json();
  assert.ok(res.ok, `${init?.method ?? 'GET'} ${url}: ${res.status} ${JSON.stringify(body)}`);
  return body;
}

// Every message of a stream: the scene, the decoded frames and the end message.
function streamRun(wsUrl, run) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(`${wsUrl}?run=${encodeURIComponent(run)}`);
    const out = { scene: null, frames: [], end: null, texts: [] };
    const timer = setTimeout(() => { ws.terminate(); reject(new Error('stream: no end in 30 s')); },
                             30000);
    ws.on('message', (data, isBinary) => {
      if (isBinary) {
        out.frames.push(shapes.decodeFrame(data));
        return;
      }
      const msg = JSON.parse(data.toString());
      out.texts.push(msg);
      if (msg.type === 'scene' && !out.scene) out.scene = msg;
      if (msg.type === 'end') {
        out.end = msg;
        clearTimeout(timer);
        ws.close();
        resolve(out);
      }
    });
    ws.on('error', (e) => { clearTimeout(timer); reject(e); });
  });
}

describe('against the core (flexmbd serve)', () => {
  let server = null, dir = null;

  before(async () => {
    dir = fs.mkdtempSync(path.join(os.tmpdir(), 'flexmbd-shapes-'));
    fs.writeFileSync(path.join(dir, `${model.name}.json`), JSON.stringify(model, null, 2));
    assert.ok(fs.existsSync(binary), `no flexmbd binary at ${binary} (cmake --build build --target flexmbd)`);
    try {
      server = await startServer(binary, dir);
    } catch (e) {
      await stopServer(startServer.last);
      throw e;
    }
  });

  after(async () => {
    await stopServer(server?.child ?? startServer.last);
    if (dir) fs.rmSync(dir, { recursive: true, force: true });
  });

  test('positions rebuilt from the float32 frames match the position sensors', { timeout: 60000 },
       async () => {
    const started = await json(`${server.http}/api/runs`, {
      method: 'POST', headers: { 'content-type': 'application/json' },
      body: JSON.stringify({ model: model.name }),
    });
    const id = started.id;
    let status = started;
    const deadline = Date.now() + 30000;
    while (!['done', 'failed', 'cancelled'].includes(status.status)) {
      assert.ok(Date.now() < deadline, `run ${id} still ${status.status} after 30 s`);
      await new Promise((r) => setTimeout(r, 50));
      status = await json(`${server.http}/api/runs/${id}`);
    }
    assert.equal(status.status, 'done', `run ${id}: ${status.error}`);
    const result = await json(`${server.http}/api/runs/${id}/result`);
    assert.ok(Array.isArray(result.t) && Array.isArray(result['cable0.x']),
              `result JSON without top-level columns (an old binary?): ${Object.keys(result)}`);
    const stream = await streamRun(server.ws, id);
    const { scene, frames, end } = stream;

    // The scene and frames as docs/streaming.md says.
    assert.ok(scene, 'a scene message first');
    assert.equal(stream.texts[0].type, 'scene');
    assert.equal(end.status, 'done');
    assert.equal(frames.length, 21);
    frames.forEach((f, i) => {
      assert.equal(f.kind, 1);
      assert.equal(f.index, i);
      assert.equal(f.q.length, scene.frame.coordinates);
    });
    const body = Object.fromEntries(scene.bodies.map((b) => [b.name, b]));
    let next = 0;
    for (const b of scene.bodies) { // the bodies cover the coordinates in order
      assert.equal(b.offset, next, `${b.name}.offset`);
      next += b.size;
    }
    assert.equal(next, scene.frame.coordinates);
    assert.equal(body.cable.formulation, 'ancf-cable');
    // Each body says how it is drawn (its formulation's descriptor in core/bodies).
    assert.equal(body.cable.drawing, 'hermite-curve');
    assert.equal(body.beam.drawing, 'hermite-curve');
    assert.equal(body.plate.drawing, 'adini-surface');
    assert.equal(body.modal.drawing, 'modal-mesh');
    assert.equal(body.cable.coordinates_per_node, 6);
    assert.equal(body.cable.nodes, 4);
    assert.ok(Math.abs(body.cable.element_length - 1 / 3) < 1e-15);
    assert.equal(body.beam.coordinates_per_node, 12);
    assert.deepEqual(body.plate.grid, [3, 3]);
    assert.deepEqual(body.plate.element_size, [0.2, 0.15]);
    assert.equal(body.modal.formulation, 'modal');
    assert.equal(body.modal.modes, 3);
    assert.equal(body.modal.phi.length, 3);

    const sensor = (name, row) => ['x', 'y', 'z'].map((c) => result[`${name}.${c}`][row]);
    const rowAt = (t) => result.t.findIndex((x) => Math.abs(x - t) < 1e-9);
    const frameAt = (t) => frames.find((f) => Math.abs(f.t - t) < 1e-9);

    // The modal display node at each sensor station: the FE node at from + s (to - from) in the
    // reference configuration (frame 0, a = 0).
    const q0 = frameAt(0).q;
    const modalNode = S_MODAL.map((s) => {
      const target = MODAL.from.map((x, i) => x + s * (MODAL.to[i] - x));
      let best = -1, bestD = Infinity;
      body.modal.nodes.forEach((_, n) => {
        const d = dist(shapes.modalPoint(body.modal, q0, n), target);
        if (d < bestD) [best, bestD] = [n, d];
      });
      assert.ok(bestD < 1e-6, `no modal display node at s = ${s} (nearest ${bestD} m)`);
      return best;
    });

    const TOL = 2e-6; // m: float32 frames of a ~2 m scene
    let worst = 0;
    const check = (a, b, what) => {
      worst = Math.max(worst, dist(a, b));
      near(a, b, TOL, what);
    };
    for (const t of [0, 0.1, 0.2]) {
      const row = rowAt(t), f = frameAt(t);
      assert.ok(row >= 0 && f, `a result row and a frame at t = ${t}`);
      S_CURVE.forEach((s, i) => {
        check(shapes.cablePoint(body.cable, f.q, s).position, sensor(`cable${i}`, row),
              `cable s = ${s}, t = ${t}`);
        check(shapes.beamPoint(body.beam, f.q, s).position, sensor(`beam${i}`, row),
              `beam s = ${s}, t = ${t}`);
      });
      UV.forEach(([u, v], i) => {
        check(shapes.platePoint(body.plate, f.q, u, v).position, sensor(`plate${i}`, row),
              `plate uv = [${u}, ${v}], t = ${t}`);
      });
      S_MODAL.forEach((s, i) => {
        check(shapes.modalPoint(body.modal, f.q, modalNode[i]), sensor(`modal${i}`, row),
              `modal s = ${s}, t = ${t}`);
      });
    }
    console.log(`# shapes.js vs core: largest distance ${worst.toExponential(2)} m over ` +
                `${3 * (2 * S_CURVE.length + UV.length + S_MODAL.length)} points`);

    // The comparison is not of the reference shape: everything moved and bent.
    const qEnd = frameAt(0.2).q;
    const moved = (p0, p1) => dist(p0, p1);
    const cableTip = shapes.cablePoint(body.cable, qEnd, 1).position;
    assert.ok(moved(cableTip, CABLE.to) > 0.01, `cable tip moved ${moved(cableTip, CABLE.to)} m`);
    const cableMid = shapes.cablePoint(body.cable, qEnd, 0.5).position;
    const chordMid = [0, 1, 2].map((i) => (CABLE.from[i] + cableTip[i]) / 2);
    assert.ok(dist(cableMid, chordMid) > 0.01, 'the cable bends (its middle is off the chord)');
    const beamTip = shapes.beamPoint(body.beam, qEnd, 1).position;
    assert.ok(moved(beamTip, BEAM.to) > 0.01, `beam tip moved ${moved(beamTip, BEAM.to)} m`);
    const corner = shapes.platePoint(body.plate, qEnd, 1, 1).position;
    assert.ok(moved(corner, [0.4, 2.3, 0]) > 0.01, 'plate corner moved');
    const modalTip = shapes.modalPoint(body.modal, qEnd, modalNode[1]);
    assert.ok(moved(modalTip, MODAL.to) > 0.01, `modal tip moved ${moved(modalTip, MODAL.to)} m`);
    const a = Array.from(qEnd.subarray(body.modal.modal_coordinates,
                                       body.modal.modal_coordinates + body.modal.modes));
    assert.ok(a.some((x) => Math.abs(x) > 1e-6), `modal coordinates ${a}`);

    // The drawing samples pass through the same points.
    const curve = shapes.sampleCurve(body.cable, qEnd, 6); // s = 0.5 is sample 9 of 18
    near(curve.subarray(27, 30), sensor('cable2', rowAt(0.2)), TOL, 'sampleCurve at s = 0.5');
    const surf = shapes.sampleSurface(body.plate, qEnd, 2); // uv [0.5, 0.5] is (2, 2) of 5 x 5
    assert.equal(surf.nu, 5);
    const k = 3 * (2 * surf.nu + 2);
    near(surf.positions.subarray(k, k + 3), sensor('plate1', rowAt(0.2)), TOL, 'sampleSurface');
    const line = shapes.sampleCurve(body.modal, qEnd);
    assert.equal(line.length, 3 * body.modal.nodes.length);
    near(line.subarray(line.length - 3), sensor('modal1', rowAt(0.2)), TOL, 'modal line end');
  });
});

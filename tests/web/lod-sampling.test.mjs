// web/src/lod.js in Node: the level of detail of ANCF cables and plates.
// - A small mesh is sampled exactly as before the LOD (shapes.js sampleCurve / sampleSurface
//   at 8 and 6 samples per element), whatever the view.
// - A large mesh gets about one point per CURVE_PIXELS (SURFACE_PIXELS) pixels of screen,
//   within the bounds, and every point it draws is the body's own shape-function point at the
//   point's s (u, v) (shapes.js cablePoint / platePoint, at full resolution).
// - The part of a body out of view gets few points, the part in view the rest.
import { test, describe } from 'node:test';
import assert from 'node:assert/strict';
import * as shapes from '../../web/src/shapes.js';
import * as lod from '../../web/src/lod.js';

// A cable of ne elements along a quarter circle of radius R in the xy plane (exact r and unit
// tangent r_x at the nodes; 6 coordinates per node, from q[0]).
function arcCable(ne, R = 1) {
  const L = (Math.PI / 2) * R;
  const body = { name: 'c', drawing: 'hermite-curve', offset: 0, nodes: ne + 1,
                 coordinates_per_node: 6, element_length: L / ne, node_layout: 'r,r_x' };
  const q = new Float64Array(6 * (ne + 1));
  for (let i = 0; i <= ne; ++i) {
    const a = (i / ne) * (Math.PI / 2);
    q.set([R * Math.cos(a), R * Math.sin(a), 0, -Math.sin(a), Math.cos(a), 0], 6 * i);
  }
  return { body, q };
}

// A plate of n x n elements on 1 m x 1 m, bent into z = 0.1 sin(2 x) cos(y) (r, r_x, r_y,
// r_z per node, 12 coordinates, from q[0]).
function bentPlate(n) {
  const body = { name: 'p', drawing: 'adini-surface', offset: 0, grid: [n + 1, n + 1],
                 element_size: [1 / n, 1 / n] };
  const q = new Float64Array(12 * (n + 1) * (n + 1));
  for (let j = 0; j <= n; ++j)
    for (let i = 0; i <= n; ++i) {
      const x = i / n, y = j / n;
      const z = 0.1 * Math.sin(2 * x) * Math.cos(y);
      const zx = 0.2 * Math.cos(2 * x) * Math.cos(y), zy = -0.1 * Math.sin(2 * x) * Math.sin(y);
      q.set([x, y, z, 1, 0, zx, 0, 1, zy, 0, 0, 1], 12 * (j * (n + 1) + i));
    }
  return { body, q };
}

// A camera looking down z: world (x0, y0) at the view's left bottom, `pixelsPerMetre`,
// width x height pixels (clip = ndc, w = 1).
function topView(x0, y0, pixelsPerMetre, width = 800, height = 600) {
  const sx = (2 * pixelsPerMetre) / width, sy = (2 * pixelsPerMetre) / height;
  const m = new Float64Array(16);
  m[0] = sx; m[12] = -1 - sx * x0;
  m[5] = sy; m[13] = -1 - sy * y0;
  m[10] = 1; m[15] = 1;
  return { m, width, height };
}

const dist = (a, b, i = 0) => Math.hypot(a[i] - b[0], a[i + 1] - b[1], a[i + 2] - b[2]);

describe('spreadSamples', () => {
  test('elements wanting their full resolution get k / cap of each, every node included', () => {
    const want = new Float64Array([9, 8, 100]), element = new Int32Array(25), frac = new Float64Array(25);
    assert.equal(lod.spreadSamples(want, 3, 8, 32, 1024, element, frac), 25);
    for (let k = 0; k < 25; ++k) {
      const e = Math.min(Math.floor(k / 8), 2);
      assert.equal(element[k], e, `point ${k}`);
      assert.equal(frac[k], (k - 8 * e) / 8, `point ${k}`);
    }
  });

  test('points go where the wanted intervals are, within the bounds', () => {
    // 100 elements: the first 50 want 2 intervals each, the rest are out of view.
    const ne = 100, want = new Float64Array(ne).map((_, e) => (e < 50 ? 2 : lod.OFFSCREEN));
    const element = new Int32Array(801), frac = new Float64Array(801);
    const n = lod.spreadSamples(want, ne, 8, 32, 1024, element, frac);
    assert.equal(n, Math.round(100 + 50 * lod.OFFSCREEN) + 1);
    const inView = Array.from(element.subarray(0, n)).filter((e) => e < 50).length;
    assert.ok(inView >= 99, `${inView} of ${n} points on the elements in view`);
    assert.equal(element[n - 1], ne - 1);
    assert.equal(frac[n - 1], 1);
    // Too many wanted: brought down to the upper bound; too few: up to the lower.
    const many = new Float64Array(2000).fill(8);
    assert.equal(lod.spreadSamples(many, 2000, 8, 32, 1024, new Int32Array(1025), new Float64Array(1025)), 1025);
    const few = new Float64Array(2000).fill(0.001);
    assert.equal(lod.spreadSamples(few, 2000, 8, 32, 1024, new Int32Array(1025), new Float64Array(1025)), 33);
  });
});

describe('CurveSampler', () => {
  test('a 3-element cable keeps its 8 points per element, near or far', () => {
    const { body, q } = arcCable(3);
    const full = shapes.sampleCurve(body, q, 8);
    for (const ppm of [5, 400, 1e5]) {
      const s = new lod.CurveSampler(body);
      assert.equal(s.pick(topView(-0.2, -0.2, ppm), q), 25);
      const points = new Float32Array(3 * s.capacity);
      s.evaluate(q, points, null);
      for (let k = 0; k < 25; ++k)
        assert.ok(dist(points, full.subarray(3 * k), 3 * k) < 1e-6, `point ${k} at ${ppm} px/m`);
    }
  });

  test('a 2000-element cable: about one point per 3 pixels, each on the cable at its s', () => {
    const { body, q } = arcCable(2000);
    const s = new lod.CurveSampler(body);
    // 400 px/m: the quarter circle (1.571 m) is 628 px long, its chords a little less.
    const n = s.pick(topView(-0.2, -0.2, 400), q);
    const expected = (400 * Math.PI / 2) / lod.CURVE_PIXELS;
    assert.ok(Math.abs(n - 1 - expected) < 0.02 * expected, `${n} points, about ${expected} expected`);
    assert.ok(n < 2000 * 8 + 1);
    const points = new Float32Array(3 * s.capacity);
    s.evaluate(q, points, null);
    let last = -1, worst = 0;
    for (let k = 0; k < n; ++k) {
      const at = s.s(k);
      assert.ok(at > last, `s not increasing at point ${k}`);
      last = at;
      const exact = shapes.cablePoint(body, q, at).position;
      worst = Math.max(worst, dist(points, exact, 3 * k));
      // And on the circle: the cable is where the nodes say.
      assert.ok(Math.abs(Math.hypot(points[3 * k], points[3 * k + 1]) - 1) < 1e-6, `point ${k} off the arc`);
    }
    assert.equal(s.s(0), 0);
    assert.equal(s.s(n - 1), 1);
    assert.ok(worst < 1e-6, `a point is ${worst} m from the cable's own at its s`);
    // Evenly spread on screen: no gap much above 3 px.
    let gap = 0;
    for (let k = 1; k < n; ++k) gap = Math.max(gap, 400 * dist(points, points.subarray(3 * k - 3), 3 * k));
    assert.ok(gap < 1.5 * lod.CURVE_PIXELS, `a gap of ${gap.toFixed(2)} px`);
  });

  test('zoomed in on the start: the points go there; far closer, the upper bound holds', () => {
    const { body, q } = arcCable(2000);
    const s = new lod.CurveSampler(body);
    // 5000 px/m from (0.92, 0.02): the view (0.16 m x 0.12 m) holds the arc from y = 0.02
    // to 0.14, s from 0.0127 to 0.0894 (600 px: 200 intervals); the other 1850 elements are
    // out of view (1/64 of an interval each).
    const n = s.pick(topView(0.92, 0.02, 5000), q);
    const inView = Array.from({ length: n }, (_, k) => s.s(k)).filter((x) => x > 0.0127 && x < 0.0894).length;
    assert.ok(Math.abs(inView - 200) <= 4, `${inView} of ${n} points in view, 200 expected`);
    assert.ok(n - inView < 40, `${n - inView} points out of view`);
    // The whole arc at 4000 px/m (6283 px) wants 2094 intervals: 1024 it gets.
    assert.equal(s.pick(topView(-0.2, -0.2, 4000, 8000, 6000), q), lod.CURVE_MAX_INTERVALS + 1);
  });
});

describe('SurfaceSampler', () => {
  test('a 2x2 plate keeps its 6 points per element side', () => {
    const { body, q } = bentPlate(2);
    const full = shapes.sampleSurface(body, q, 6);
    const s = new lod.SurfaceSampler(body);
    s.pick(topView(-0.1, -0.1, 500), q);
    assert.deepEqual([s.nu, s.nv], [full.nu, full.nv]);
    const points = new Float32Array(3 * s.nu * s.nv);
    s.evaluate(q, points);
    for (let k = 0; k < s.nu * s.nv; ++k)
      assert.ok(dist(points, full.positions.subarray(3 * k), 3 * k) < 1e-6, `point ${k}`);
  });

  test('a 32x32 plate: a grid of about one point per 4 pixels, each on the plate at its uv', () => {
    const { body, q } = bentPlate(32);
    const s = new lod.SurfaceSampler(body);
    s.pick(topView(-0.1, -0.1, 300), q);  // 300 px a side
    const expected = 300 / lod.SURFACE_PIXELS + 1;
    for (const n of [s.nu, s.nv]) assert.ok(Math.abs(n - expected) <= 2, `${n} points, ${expected} expected`);
    const points = new Float32Array(3 * s.nu * s.nv);
    s.evaluate(q, points);
    let worst = 0;
    for (let j = 0; j < s.nv; ++j)
      for (let i = 0; i < s.nu; ++i) {
        const [u, v] = s.uv(i, j);
        worst = Math.max(worst, dist(points, shapes.platePoint(body, q, u, v).position, 3 * (j * s.nu + i)));
      }
    assert.ok(worst < 1e-6, `a point is ${worst} m from the plate's own at its uv`);
    assert.deepEqual(s.uv(0, 0), [0, 0]);
    assert.deepEqual(s.uv(s.nu - 1, s.nv - 1), [1, 1]);
  });
});

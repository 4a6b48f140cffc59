// Level of detail for ANCF cables, beams and plates: the page draws them at the resolution
// of the screen rather than of the mesh. Pure JS (ES module): no DOM, no three.js.
//
// How many points, and where:
// - Each element wants one sample interval per CURVE_PIXELS (SURFACE_PIXELS) pixels of its
//   length on screen: the distance between its end nodes projected with the camera's matrix
//   (an element out of view wants OFFSCREEN of an interval), at most the page's fixed
//   resolution per element (8 along a beam, 6 along a plate side: small meshes look as they
//   always did).
// - The wanted intervals are added up over the body (for a plate, per element column along u
//   and per element row along v, the largest over the rows / columns) and brought within
//   [MIN_INTERVALS, MAX_INTERVALS] (never above the fixed resolution); the samples are then
//   spread evenly over the cumulative wanted count, so that an element of 2 wanted intervals
//   gets twice the points of one of 1 and the view's near end more than its far end.
// - Each sample knows its element and its local coordinate, and the shape-function weights
//   there are computed once per pick (CurveSampler.pick, SurfaceSampler.pick); drawing a
//   frame is then a weighted sum of nodal vectors per sample (evaluate), into preallocated
//   arrays.
// A mesh at its fixed resolution or coarser on screen is sampled exactly as before the LOD
// (the same points: 8 per element, every node included).
import { adiniWeightsInto, hasDirectors, hermiteValues } from './shapes.js';

/** Samples per element at full resolution (the page's drawing before the LOD). */
export const CURVE_SAMPLES_PER_ELEMENT = 8;
export const SURFACE_SAMPLES_PER_ELEMENT = 6;
/** Screen pixels per sample interval wanted. */
export const CURVE_PIXELS = 3;
export const SURFACE_PIXELS = 8;
/** Bounds on the intervals along a curve, and along each side of a surface. */
export const CURVE_MIN_INTERVALS = 32, CURVE_MAX_INTERVALS = 1024;
export const SURFACE_MIN_INTERVALS = 24, SURFACE_MAX_INTERVALS = 128;
/** Wanted intervals of an element out of view. */
export const OFFSCREEN = 1 / 64;

/**
 * A camera for picking: `m` the 16 numbers of world-to-clip (projection x view, column-major as
 * three.js Matrix4.elements), `width` and `height` the drawing buffer's pixels.
 * projectNodes writes each point's pixel coordinates into xy (2 per point) and whether it is in
 * front of the camera into front (1/0); point k is at q[base + stride k .. +3].
 */
export function projectNodes(camera, q, base, stride, count, xy, front) {
  const m = camera.m, hw = camera.width / 2, hh = camera.height / 2;
  for (let k = 0; k < count; ++k) {
    const o = base + stride * k, x = q[o], y = q[o + 1], z = q[o + 2];
    const cx = m[0] * x + m[4] * y + m[8] * z + m[12];
    const cy = m[1] * x + m[5] * y + m[9] * z + m[13];
    const cw = m[3] * x + m[7] * y + m[11] * z + m[15];
    if (cw > 1e-12) {
      xy[2 * k] = hw * (1 + cx / cw);
      xy[2 * k + 1] = hh * (1 + cy / cw);
      front[k] = 1;
    } else {
      xy[2 * k] = xy[2 * k + 1] = 0;
      front[k] = 0;
    }
  }
}

/**
 * Wanted sample intervals of the segment between projected points a and b (indices into xy):
 * its length on screen over `pixels`, OFFSCREEN when both ends are beyond the same edge of the
 * view, `cap` when one is behind the camera (close by). At most cap.
 */
export function segmentWant(camera, xy, front, a, b, pixels, cap) {
  if (!front[a] || !front[b]) return front[a] || front[b] ? cap : OFFSCREEN;
  const ax = xy[2 * a], ay = xy[2 * a + 1], bx = xy[2 * b], by = xy[2 * b + 1];
  const W = camera.width, H = camera.height;
  if ((ax < 0 && bx < 0) || (ax > W && bx > W) || (ay < 0 && by < 0) || (ay > H && by > H))
    return OFFSCREEN;
  return Math.min(cap, Math.max(OFFSCREEN, Math.hypot(bx - ax, by - ay) / pixels));
}

/**
 * Spreads sample points over ne elements by their wanted intervals `want` (changed in place:
 * clamped to [OFFSCREEN, cap] and scaled so that their sum is within [min, max], never above
 * ne cap). Writes the element of each point into element[] and its fraction of the element
 * (0 at its first node, 1 at its last) into frac[]; returns the number of points (intervals
 * + 1). With every element wanting cap or more, the points are k / cap of each element
 * (every node included: a point on an inner node belongs to the element that starts there,
 * as shapes.js curveElement; the last point is element ne - 1 at 1).
 */
export function spreadSamples(want, ne, cap, min, max, element, frac) {
  let W = 0;
  for (let e = 0; e < ne; ++e) {
    want[e] = Math.min(cap, Math.max(OFFSCREEN, want[e]));
    W += want[e];
  }
  const lo = Math.min(min, ne * cap), hi = Math.min(max, ne * cap);
  if (lo >= ne * cap) {
    // A small mesh: its full resolution, exactly.
    want.fill(cap, 0, ne);
    W = ne * cap;
  } else if (W > hi) {
    const s = hi / W;
    W = 0;
    for (let e = 0; e < ne; ++e) W += (want[e] *= s);
  } else {
    // Up to lo: the elements below cap scaled up together, again while some reach cap.
    for (let pass = 0; pass < 32 && W < lo * (1 - 1e-12); ++pass) {
      let full = 0, free = 0;
      for (let e = 0; e < ne; ++e) {
        if (want[e] >= cap) full += cap;
        else free += want[e];
      }
      if (free <= 0) break;
      const s = (lo - full) / free;
      W = 0;
      for (let e = 0; e < ne; ++e) {
        if (want[e] < cap) want[e] = Math.min(cap, want[e] * s);
        W += want[e];
      }
    }
  }
  const K = Math.max(1, Math.round(W));
  let e = 0, start = 0;
  for (let k = 0; k <= K; ++k) {
    const c = k === K ? W : (k * W) / K;
    while (e < ne - 1 && c >= start + want[e]) {
      start += want[e];
      ++e;
    }
    element[k] = e;
    frac[k] = k === K ? 1 : Math.min(1, Math.max(0, (c - start) / want[e]));
  }
  return K + 1;
}

/**
 * The LOD sampling of an ANCF cable or beam (`drawing` hermite-curve): up to `capacity`
 * points along its centreline, with the section's "up" (the director r_z of a beam).
 */
export class CurveSampler {
  constructor(body) {
    this.body = body;
    this.ne = body.nodes - 1;
    this.per = body.coordinates_per_node;
    this.beam = hasDirectors(body);
    this.capacity = Math.min(this.ne * CURVE_SAMPLES_PER_ELEMENT, CURVE_MAX_INTERVALS) + 1;
    this.count = 0;
    this.element = new Int32Array(this.capacity);
    this.frac = new Float64Array(this.capacity);
    this.base = new Int32Array(this.capacity);       // q index of the element's first node
    this.weights = new Float64Array(4 * this.capacity);
    this.want = new Float64Array(this.ne);
    this.xy = new Float64Array(2 * body.nodes);
    this.front = new Uint8Array(body.nodes);
  }

  /** Picks the points for `camera` (see projectNodes) from the node positions in q. */
  pick(camera, q) {
    const { body, ne, per } = this;
    projectNodes(camera, q, body.offset, per, body.nodes, this.xy, this.front);
    for (let e = 0; e < ne; ++e)
      this.want[e] = segmentWant(camera, this.xy, this.front, e, e + 1, CURVE_PIXELS,
                                 CURVE_SAMPLES_PER_ELEMENT);
    this.count = spreadSamples(this.want, ne, CURVE_SAMPLES_PER_ELEMENT, CURVE_MIN_INTERVALS,
                               CURVE_MAX_INTERVALS, this.element, this.frac);
    const L = body.element_length;
    for (let k = 0; k < this.count; ++k) {
      this.base[k] = body.offset + per * this.element[k];
      const h = hermiteValues(this.frac[k], L);
      this.weights.set(h, 4 * k);
    }
    return this.count;
  }

  /** Fraction s in [0, 1] of the body's length of point k. */
  s(k) { return (this.element[k] + this.frac[k]) / this.ne; }

  /**
   * The picked points' centreline positions in frame q into points (3 per point) and, for a
   * beam, the director r_z into ups (linear between the element's nodes).
   */
  evaluate(q, points, ups) {
    const { per, base, weights, frac } = this;
    for (let k = 0; k < this.count; ++k) {
      const b = base[k], w = 4 * k;
      const h0 = weights[w], h1 = weights[w + 1], h2 = weights[w + 2], h3 = weights[w + 3];
      const b1 = b + 3, b2 = b + per, b3 = b + per + 3, o = 3 * k;
      points[o] = h0 * q[b] + h1 * q[b1] + h2 * q[b2] + h3 * q[b3];
      points[o + 1] = h0 * q[b + 1] + h1 * q[b1 + 1] + h2 * q[b2 + 1] + h3 * q[b3 + 1];
      points[o + 2] = h0 * q[b + 2] + h1 * q[b1 + 2] + h2 * q[b2 + 2] + h3 * q[b3 + 2];
      if (ups && this.beam) {
        const f = frac[k], g = 1 - f, z0 = b + 9, z1 = b + per + 9;
        ups[o] = g * q[z0] + f * q[z1];
        ups[o + 1] = g * q[z0 + 1] + f * q[z1 + 1];
        ups[o + 2] = g * q[z0 + 2] + f * q[z1 + 2];
      }
    }
  }
}

/**
 * The LOD sampling of an ANCF plate (`drawing` adini-surface): a grid of nu x nv points on its
 * mid-surface (u fastest, point j nu + i), at most capacityU x capacityV.
 */
export class SurfaceSampler {
  constructor(body) {
    this.body = body;
    this.n = body.grid[0];
    this.neu = body.grid[0] - 1;
    this.nev = body.grid[1] - 1;
    const spe = SURFACE_SAMPLES_PER_ELEMENT;
    this.capacityU = Math.min(this.neu * spe, SURFACE_MAX_INTERVALS) + 1;
    this.capacityV = Math.min(this.nev * spe, SURFACE_MAX_INTERVALS) + 1;
    this.nu = this.nv = 0;
    this.elementU = new Int32Array(this.capacityU);
    this.fracU = new Float64Array(this.capacityU);
    this.elementV = new Int32Array(this.capacityV);
    this.fracV = new Float64Array(this.capacityV);
    // Weights of the 12 position-bearing nodal vectors (r, r_x, r_y of the 4 corners; r_z's
    // are zero in the mid-surface) per point.
    this.weights = new Float64Array(12 * this.capacityU * this.capacityV);
    this.wantU = new Float64Array(this.neu);
    this.wantV = new Float64Array(this.nev);
    const nodes = body.grid[0] * body.grid[1];
    this.xy = new Float64Array(2 * nodes);
    this.front = new Uint8Array(nodes);
    this.scratch = { v: new Float64Array(16), x: new Float64Array(16), y: new Float64Array(16),
                     rz: new Float64Array(16) };
  }

  /** Picks the grid for `camera` (see projectNodes) from the node positions in q. */
  pick(camera, q) {
    const { body, n, neu, nev } = this;
    const spe = SURFACE_SAMPLES_PER_ELEMENT;
    projectNodes(camera, q, body.offset, 12, n * body.grid[1], this.xy, this.front);
    this.wantU.fill(0);
    this.wantV.fill(0);
    for (let j = 0; j <= nev; ++j)
      for (let i = 0; i < neu; ++i) {
        const a = j * n + i;
        this.wantU[i] = Math.max(this.wantU[i], segmentWant(camera, this.xy, this.front, a, a + 1,
                                                            SURFACE_PIXELS, spe));
      }
    for (let j = 0; j < nev; ++j)
      for (let i = 0; i <= neu; ++i) {
        const a = j * n + i;
        this.wantV[j] = Math.max(this.wantV[j], segmentWant(camera, this.xy, this.front, a, a + n,
                                                            SURFACE_PIXELS, spe));
      }
    this.nu = spreadSamples(this.wantU, neu, spe, SURFACE_MIN_INTERVALS, SURFACE_MAX_INTERVALS,
                            this.elementU, this.fracU);
    this.nv = spreadSamples(this.wantV, nev, spe, SURFACE_MIN_INTERVALS, SURFACE_MAX_INTERVALS,
                            this.elementV, this.fracV);
    const [du, dv] = body.element_size, s = this.scratch;
    for (let j = 0; j < this.nv; ++j) {
      const eta = 2 * this.fracV[j] - 1;
      for (let i = 0; i < this.nu; ++i) {
        adiniWeightsInto(2 * this.fracU[i] - 1, eta, du / 2, dv / 2, s.v, s.x, s.y, s.rz);
        const o = 12 * (j * this.nu + i);
        for (let c = 0; c < 4; ++c)
          for (let k = 0; k < 3; ++k) this.weights[o + 3 * c + k] = s.v[4 * c + k];
      }
    }
    return this.nu * this.nv;
  }

  /** Fractions (u, v) in [0, 1]^2 of the plate's sides of grid point (i, j). */
  uv(i, j) {
    return [(this.elementU[i] + this.fracU[i]) / this.neu, (this.elementV[j] + this.fracV[j]) / this.nev];
  }

  /** The picked grid's mid-surface positions in frame q into points (3 per point). */
  evaluate(q, points) {
    const { n, nu, nv, weights } = this, off = this.body.offset;
    for (let j = 0; j < nv; ++j) {
      const rowNode = this.elementV[j] * n;
      for (let i = 0; i < nu; ++i) {
        const c0 = rowNode + this.elementU[i];
        // Corner nodes (i, j), (i+1, j), (i+1, j+1), (i, j+1) of the element.
        const b0 = off + 12 * c0, b1 = b0 + 12, b2 = b0 + 12 * (n + 1), b3 = b0 + 12 * n;
        const w = 12 * (j * nu + i);
        let x = 0, y = 0, z = 0;
        for (let c = 0; c < 4; ++c) {
          const b = c === 0 ? b0 : c === 1 ? b1 : c === 2 ? b2 : b3;
          for (let k = 0; k < 3; ++k) {
            const a = weights[w + 3 * c + k], p = b + 3 * k;
            x += a * q[p];
            y += a * q[p + 1];
            z += a * q[p + 2];
          }
        }
        const o = 3 * (j * nu + i);
        points[o] = x;
        points[o + 1] = y;
        points[o + 2] = z;
      }
    }
  }
}

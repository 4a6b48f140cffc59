// Shape functions of the page: the deformed geometry of every body, rebuilt from the streamed
// frames (docs/streaming.md) exactly as the C++ core computes its points, so that the page and
// the sensors show the same points. Pure JS (ES module): no DOM, no three.js.
//
// What is mirrored (keep in step with the core):
// - frames: server/scene.cpp encodeFrame (u32 kind, u32 index, f64 t, f32 q[n], little-endian);
// - ANCF cable and beam: core/bodies/ancf/hermite.h, ancf_cable.cpp, ancf_beam.cpp (the element
//   of a point s is min(floor(s ne), ne - 1), so a point on an inner node belongs to the element
//   that starts there; the centreline is cubic Hermite in r, r_x; the beam's r_y, r_z linear);
// - ANCF plate: core/bodies/ancf/adini.h, ancf_plate.cpp (Adini's rectangle in r, r_x, r_y on
//   xi, eta in [-1, 1] with half-sides a = du / 2, b = dv / 2; corners c = 0..3 at (-1, -1),
//   (1, -1), (1, 1), (-1, 1) are the grid nodes (i, j), (i+1, j), (i+1, j+1), (i, j+1);
//   the director r_z is bilinear);
// - modal and rigid bodies: core/bodies/modal/modal_body.cpp and core/math/euler.h (a point is
//   r + A(p) (u0 + Phi a), p = w, x, y, z).
//
// The q given to these functions is any array-like of numbers (the Float32Array of a frame, or
// doubles); the arithmetic is in doubles.

/** Frame kind of the binary frame messages (the only one so far). */
export const FRAME_KIND = 1;
/** Bytes before q in a frame: u32 kind, u32 index, f64 t. */
export const FRAME_HEADER_BYTES = 16;

// ---------------------------------------------------------------------------------------------
// Frames

/**
 * Decodes one binary frame message.
 * @param {ArrayBuffer|ArrayBufferView} data the message (an ArrayBuffer from a browser WebSocket
 *   with binaryType "arraybuffer", or a Node Buffer / any typed array view).
 * @returns {{kind: number, index: number, t: number, q: Float32Array}} q is a copy, n = (bytes -
 *   16) / 4 coordinates laid out as the scene's bodies say.
 * @throws {Error} when the message is shorter than the header or not 16 + 4n bytes long.
 */
export function decodeFrame(data) {
  let buffer, byteOffset, byteLength;
  if (data instanceof ArrayBuffer) {
    buffer = data;
    byteOffset = 0;
    byteLength = data.byteLength;
  } else if (ArrayBuffer.isView(data)) {
    buffer = data.buffer;
    byteOffset = data.byteOffset;
    byteLength = data.byteLength;
  } else {
    throw new TypeError('decodeFrame: expected an ArrayBuffer or a typed array');
  }
  if (byteLength < FRAME_HEADER_BYTES || (byteLength - FRAME_HEADER_BYTES) % 4 !== 0)
    throw new Error(`decodeFrame: a frame is 16 + 4n bytes, not ${byteLength}`);
  const view = new DataView(buffer, byteOffset, byteLength);
  const n = (byteLength - FRAME_HEADER_BYTES) / 4;
  const q = new Float32Array(n);
  for (let i = 0; i < n; ++i) q[i] = view.getFloat32(FRAME_HEADER_BYTES + 4 * i, true);
  return {
    kind: view.getUint32(0, true),
    index: view.getUint32(4, true),
    t: view.getFloat64(8, true),
    q,
  };
}

// ---------------------------------------------------------------------------------------------
// Rotations

/**
 * Rotation matrix of the Euler parameters (unit quaternion) p = (w, x, y, z), body to world:
 * A(p) = (2 w^2 - 1) I + 2 (e e^T + w skew(e)), e = (x, y, z), as core/math/euler.h. p is
 * normalized first (a float32 frame holds it to ~1e-7), so the result is orthonormal.
 * @returns {number[]} 9 numbers, row-major: [R00, R01, R02, R10, ...].
 */
export function quatToMatrix(w, x, y, z) {
  const n = Math.hypot(w, x, y, z);
  if (n > 0) {
    w /= n;
    x /= n;
    y /= n;
    z /= n;
  } else {
    w = 1;
  }
  const d = 2 * w * w - 1;
  return [
    d + 2 * x * x, 2 * (x * y - w * z), 2 * (x * z + w * y),
    2 * (x * y + w * z), d + 2 * y * y, 2 * (y * z - w * x),
    2 * (x * z - w * y), 2 * (y * z + w * x), d + 2 * z * z,
  ];
}

/** R v for a row-major 3x3 R (9 numbers) and a 3-vector v; returns a new [x, y, z]. */
export function rotate(R, v) {
  return [
    R[0] * v[0] + R[1] * v[1] + R[2] * v[2],
    R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
    R[6] * v[0] + R[7] * v[1] + R[8] * v[2],
  ];
}

/** R^T v (world to body for a rotation R, row-major 9 numbers); returns a new [x, y, z]. */
export function rotateTransposed(R, v) {
  return [
    R[0] * v[0] + R[3] * v[1] + R[6] * v[2],
    R[1] * v[0] + R[4] * v[1] + R[7] * v[2],
    R[2] * v[0] + R[5] * v[1] + R[8] * v[2],
  ];
}

/** Rotates v by the quaternion (w, x, y, z) (normalized first); returns a new [x, y, z]. */
export function rotateByQuaternion(w, x, y, z, v) {
  return rotate(quatToMatrix(w, x, y, z), v);
}

/**
 * The frame pose of a rigid or modal body in frame q: origin r (world) and rotation R (row-major,
 * body to world) from q[pose.position .. +3] and q[pose.quaternion .. +4] = w, x, y, z.
 * @returns {{r: number[], R: number[], p: number[]}}
 */
export function bodyPose(body, q) {
  if (!body.pose) throw new Error(`body '${body.name}' has no frame (pose)`);
  const i = body.pose.position, k = body.pose.quaternion;
  const p = [q[k], q[k + 1], q[k + 2], q[k + 3]];
  return { r: [q[i], q[i + 1], q[i + 2]], R: quatToMatrix(p[0], p[1], p[2], p[3]), p };
}

// ---------------------------------------------------------------------------------------------
// Cubic Hermite (ANCF cable and beam centreline)

/**
 * Hermite weights of r0, r_x0, r1, r_x1 at xi = x / L in [0, 1] (core/bodies/ancf/hermite.h
 * values): [h00, L h10, h01, L h11].
 */
export function hermiteValues(xi, L) {
  const x2 = xi * xi, x3 = x2 * xi;
  return [1 - 3 * x2 + 2 * x3, L * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, L * (x3 - x2)];
}

/** d/dx (1/m) of the Hermite weights at xi = x / L (hermite.h firstDerivatives). */
export function hermiteDerivatives(xi, L) {
  const x2 = xi * xi;
  return [(6 * x2 - 6 * xi) / L, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / L, 3 * x2 - 2 * xi];
}

/**
 * The element of a point at fraction s in [0, 1] of an ANCF cable or beam, as the core's
 * addMarker: x = s ne, e = min(floor(x), ne - 1), xi = x - e. (s is clamped to [0, 1].)
 * @returns {{element: number, xi: number}}
 */
export function curveElement(body, s) {
  const ne = body.nodes - 1;
  const c = Math.min(Math.max(s, 0), 1);
  const x = c * ne;
  const e = Math.min(Math.floor(x), ne - 1);
  return { element: e, xi: x - e };
}

// Throws unless the scene draws `body` as `kind` (its `drawing`, docs/streaming.md).
function checkDrawing(body, kind) {
  if (body.drawing !== kind)
    throw new Error(`body '${body.name}' is drawn as ${body.drawing}, not ${kind}`);
}

// True when a curve's nodes carry the cross-section directors r_y, r_z (its `node_layout`).
export function hasDirectors(body) {
  const layout = (body.node_layout ?? '').split(',');
  return layout.includes('r_y') && layout.includes('r_z');
}

// Sum of w[k] times the 3-vector at q[base[k]] into out (at out[o..o+2]).
function combine(q, base, w, out, o) {
  let x = 0, y = 0, z = 0;
  for (let k = 0; k < w.length; ++k) {
    const i = base[k];
    x += w[k] * q[i];
    y += w[k] * q[i + 1];
    z += w[k] * q[i + 2];
  }
  out[o] = x;
  out[o + 1] = y;
  out[o + 2] = z;
}

// Indices in q of r0, r_x0, r1, r_x1 of element e of a cable or beam.
function centreline(body, e) {
  const per = body.coordinates_per_node;
  const n0 = body.offset + per * e, n1 = n0 + per;
  return [n0, n0 + 3, n1, n1 + 3];
}

// Position and tangent (and the beam's directors) of element e at xi into out arrays.
function curveAt(body, q, e, xi, pos, po, tan, to, ry, rz, dirOffset) {
  const L = body.element_length;
  const base = centreline(body, e);
  combine(q, base, hermiteValues(xi, L), pos, po);
  if (tan) combine(q, base, hermiteDerivatives(xi, L), tan, to);
  if (ry || rz) {
    const per = body.coordinates_per_node;
    const n0 = body.offset + per * e, n1 = n0 + per;
    const lin = [1 - xi, xi];
    if (ry) combine(q, [n0 + 6, n1 + 6], lin, ry, dirOffset);
    if (rz) combine(q, [n0 + 9, n1 + 9], lin, rz, dirOffset);
  }
}

/**
 * A point of an ANCF cable at fraction s in [0, 1] of its reference length (from `from` to
 * `to`), in frame q: the centreline position (what a `position` sensor at s gives) and the
 * tangent r_x there (d r / d x, x in metres along the reference length; unit length when
 * unstretched).
 * Uses body.offset, body.nodes, body.coordinates_per_node (6: r, r_x) and body.element_length.
 * @returns {{position: number[], tangent: number[], element: number, xi: number}}
 */
export function cablePoint(body, q, s) {
  checkDrawing(body, 'hermite-curve');
  const { element, xi } = curveElement(body, s);
  const position = [0, 0, 0], tangent = [0, 0, 0];
  curveAt(body, q, element, xi, position, 0, tangent, 0, null, null, 0);
  return { position, tangent, element, xi };
}

/**
 * A point of a fully parameterized ANCF beam at fraction s in [0, 1], in frame q: the
 * centreline position and tangent r_x as for the cable (Hermite in r, r_x), and the
 * cross-section directors r_y (width direction) and r_z (`up`, height direction), interpolated
 * linearly between the element's nodes (12 coordinates per node: r, r_x, r_y, r_z).
 * @returns {{position: number[], tangent: number[], ry: number[], rz: number[], element: number,
 *   xi: number}}
 */
export function beamPoint(body, q, s) {
  checkDrawing(body, 'hermite-curve');
  if (!hasDirectors(body)) throw new Error(`body '${body.name}' has no directors r_y, r_z`);
  const { element, xi } = curveElement(body, s);
  const position = [0, 0, 0], tangent = [0, 0, 0], ry = [0, 0, 0], rz = [0, 0, 0];
  curveAt(body, q, element, xi, position, 0, tangent, 0, ry, rz, 0);
  return { position, tangent, ry, rz, element, xi };
}

// ---------------------------------------------------------------------------------------------
// Adini rectangle (ANCF plate mid-surface)

/** Corner signs of the Adini element: c = 0..3 at (-1, -1), (1, -1), (1, 1), (-1, 1). */
export function cornerXi(c) {
  return c === 1 || c === 2 ? 1 : -1;
}
export function cornerEta(c) {
  return c >= 2 ? 1 : -1;
}

/**
 * Weights of the element's 16 nodal vectors (corner c: 4c + 0 r, +1 r_x, +2 r_y, +3 r_z) in the
 * mid-surface position and its x, y derivatives at (xi, eta) in [-1, 1]^2, on an element of
 * half-sides a (along u) and b (along v), metres; as core/bodies/ancf/adini.h midSurface (the
 * r_z weights are zero there). Also the bilinear weights of the directors r_z.
 * @returns {{v: Float64Array, x: Float64Array, y: Float64Array, rz: Float64Array}} 16 each.
 */
export function adiniWeights(xi, eta, a, b) {
  const v = new Float64Array(16), wx = new Float64Array(16), wy = new Float64Array(16);
  const rz = new Float64Array(16);
  adiniWeightsInto(xi, eta, a, b, v, wx, wy, rz);
  return { v, x: wx, y: wy, rz };
}

/**
 * adiniWeights into given arrays of 16 (v, wx, wy, rz; every entry written): for callers that
 * must not allocate (lod.js).
 */
export function adiniWeightsInto(xi, eta, a, b, v, wx, wy, rz) {
  for (let c = 0; c < 4; ++c) {
    const xs = cornerXi(c), es = cornerEta(c);
    const x0 = xi * xs, e0 = eta * es;
    const Q = 2 + x0 + e0 - x0 * x0 - e0 * e0;
    const P = Q + (1 + x0) * (1 - 2 * x0), R = Q + (1 + e0) * (1 - 2 * e0);
    v[4 * c] = ((1 + x0) * (1 + e0) * Q) / 8;
    wx[4 * c] = (xs * ((1 + e0) * P)) / 8 / a;
    wy[4 * c] = (es * ((1 + x0) * R)) / 8 / b;
    // g(p, r) = (1 + p)^2 (p - 1) (1 + r) / 8 and its derivatives in p and r.
    const gv = ((1 + x0) * (1 + x0) * (x0 - 1) * (1 + e0)) / 8;
    const gp = ((1 + x0) * (3 * x0 - 1) * (1 + e0)) / 8;
    const gq = ((1 + x0) * (1 + x0) * (x0 - 1)) / 8;
    v[4 * c + 1] = a * xs * gv;
    wx[4 * c + 1] = gp;
    wy[4 * c + 1] = (a * xs * es * gq) / b;
    const hv = ((1 + e0) * (1 + e0) * (e0 - 1) * (1 + x0)) / 8;
    const hp = ((1 + e0) * (3 * e0 - 1) * (1 + x0)) / 8;
    const hq = ((1 + e0) * (1 + e0) * (e0 - 1)) / 8;
    v[4 * c + 2] = b * es * hv;
    wy[4 * c + 2] = hp;
    wx[4 * c + 2] = (b * es * xs * hq) / a;
    v[4 * c + 3] = 0;
    wx[4 * c + 3] = 0;
    wy[4 * c + 3] = 0;
    rz[4 * c + 3] = ((1 + xi * xs) * (1 + eta * es)) / 4;
    rz[4 * c] = rz[4 * c + 1] = rz[4 * c + 2] = 0;
  }
}

/**
 * The element of a point at fractions (u, v) in [0, 1]^2 of an ANCF plate and its local
 * coordinates, as the core's addMarker: x = u nu, ie = min(floor(x), nu - 1),
 * xi = 2 (x - ie) - 1 (likewise v, je, eta). (u, v are clamped to [0, 1].)
 * @returns {{ie: number, je: number, xi: number, eta: number}}
 */
export function plateElement(body, u, v) {
  const nu = body.grid[0] - 1, nv = body.grid[1] - 1;
  const x = Math.min(Math.max(u, 0), 1) * nu, y = Math.min(Math.max(v, 0), 1) * nv;
  const ie = Math.min(Math.floor(x), nu - 1), je = Math.min(Math.floor(y), nv - 1);
  return { ie, je, xi: 2 * (x - ie) - 1, eta: 2 * (y - je) - 1 };
}

// Indices in q of the 16 nodal vectors of plate element (ie, je), corner by corner.
function plateVectors(body, ie, je) {
  const n = body.grid[0];
  const corners = [je * n + ie, je * n + ie + 1, (je + 1) * n + ie + 1, (je + 1) * n + ie];
  const base = new Array(16);
  for (let c = 0; c < 4; ++c)
    for (let k = 0; k < 4; ++k) base[4 * c + k] = body.offset + 12 * corners[c] + 3 * k;
  return base;
}

function plateAt(body, q, ie, je, xi, eta, pos, po, extras) {
  const [du, dv] = body.element_size;
  const w = adiniWeights(xi, eta, du / 2, dv / 2);
  const base = plateVectors(body, ie, je);
  combine(q, base, w.v, pos, po);
  if (extras) {
    combine(q, base, w.x, extras.rx, 0);
    combine(q, base, w.y, extras.ry, 0);
    combine(q, base, w.rz, extras.rz, 0);
  }
}

/**
 * A point of an ANCF plate at fractions (u, v) in [0, 1]^2 of its sides, in frame q: the
 * Adini mid-surface position (what a `position` sensor at uv gives), its gradients r_x, r_y
 * (per metre along u and v) and the bilinear director r_z.
 * Uses body.offset, body.grid = [nu + 1, nv + 1] (node j (nu + 1) + i, 12 coordinates each:
 * r, r_x, r_y, r_z) and body.element_size = [du, dv] (m).
 * @returns {{position: number[], rx: number[], ry: number[], rz: number[], ie: number,
 *   je: number, xi: number, eta: number}}
 */
export function platePoint(body, q, u, v) {
  checkDrawing(body, 'adini-surface');
  const el = plateElement(body, u, v);
  const position = [0, 0, 0];
  const extras = { rx: [0, 0, 0], ry: [0, 0, 0], rz: [0, 0, 0] };
  plateAt(body, q, el.ie, el.je, el.xi, el.eta, position, 0, extras);
  return { position, ...extras, ...el };
}

// ---------------------------------------------------------------------------------------------
// Modal and rigid bodies

/**
 * Deformed world position of display node `nodeIndex` (an index into body.nodes) of a modal
 * body in frame q: r + R(p) (u0 + sum_k phi[k][3 node + i] a_k), with r = q[pose.position ..],
 * p = q[pose.quaternion .. +3] (w, x, y, z) and a = q[modal_coordinates .. + modes].
 * @returns {number[]} [x, y, z]
 */
export function modalPoint(body, q, nodeIndex, pose = bodyPose(body, q)) {
  const u0 = body.nodes[nodeIndex];
  const u = [u0[0], u0[1], u0[2]];
  const nm = body.phi ? body.phi.length : 0;
  const a0 = body.modal_coordinates;
  for (let k = 0; k < nm; ++k) {
    const ak = q[a0 + k], phi = body.phi[k];
    for (let i = 0; i < 3; ++i) u[i] += phi[3 * nodeIndex + i] * ak;
  }
  const x = rotate(pose.R, u);
  return [pose.r[0] + x[0], pose.r[1] + x[1], pose.r[2] + x[2]];
}

/**
 * World position of a point given in body axes (from the frame origin: a rigid body's centre of
 * mass) of a body with a frame (rigid, or a beam or plate with the rigid formulation) in frame
 * q: r + R(p) localPoint.
 * @returns {number[]} [x, y, z]
 */
export function rigidPoint(body, q, localPoint, pose = bodyPose(body, q)) {
  const x = rotate(pose.R, localPoint);
  return [pose.r[0] + x[0], pose.r[1] + x[1], pose.r[2] + x[2]];
}

/**
 * World positions of all display nodes of a body with a frame (modal: deformed; rigid beams
 * and plates: the scene's end points or corners) in frame q, in body.nodes order.
 * @returns {Float32Array} 3 numbers per node
 */
export function framedNodes(body, q) {
  const pose = bodyPose(body, q);
  const out = new Float32Array(3 * body.nodes.length);
  for (let n = 0; n < body.nodes.length; ++n) {
    const x = body.drawing === 'modal-mesh' ? modalPoint(body, q, n, pose)
                                            : rigidPoint(body, q, body.nodes[n], pose);
    out.set(x, 3 * n);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Sampling for drawing

/**
 * Points along a beam's or cable's centreline in frame q, from `from` to `to`:
 * - ANCF cable or beam: samplesPerElement points per element (the element's start node
 *   included) plus the last node, ne * samplesPerElement + 1 points in all;
 * - modal beam: the deformed display nodes in `line` order (samplesPerElement unused);
 * - rigid beam: its two end points.
 * @returns {Float32Array} xyz, 3 numbers per point
 */
export function sampleCurve(body, q, samplesPerElement = 8) {
  if (body.drawing === 'hermite-curve') {
    const spe = Math.max(1, Math.floor(samplesPerElement)), ne = body.nodes - 1;
    const out = new Float32Array(3 * (ne * spe + 1));
    const p = [0, 0, 0];
    for (let i = 0; i <= ne * spe; ++i) {
      const e = Math.min(Math.floor(i / spe), ne - 1);
      curveAt(body, q, e, (i - e * spe) / spe, p, 0, null, 0, null, null, 0);
      out.set(p, 3 * i);
    }
    return out;
  }
  if (body.pose && Array.isArray(body.nodes)) {
    const nodes = framedNodes(body, q);
    const order = body.line || body.nodes.map((_, i) => i);
    const out = new Float32Array(3 * order.length);
    order.forEach((n, i) => out.set(nodes.subarray(3 * n, 3 * n + 3), 3 * i));
    return out;
  }
  throw new Error(`sampleCurve: body '${body.name}' (${body.drawing}) is not a curve`);
}

/**
 * The centreline points of sampleCurve for an ANCF cable or beam, with the tangent r_x at each
 * and, for the beam, the linearly interpolated directors r_y and r_z (null for a cable), for
 * drawing a swept cross-section.
 * @returns {{positions: Float32Array, tangents: Float32Array, ry: Float32Array|null,
 *   rz: Float32Array|null, count: number}}
 */
export function sampleCurveFrames(body, q, samplesPerElement = 8) {
  checkDrawing(body, 'hermite-curve');
  const beam = hasDirectors(body);
  const spe = Math.max(1, Math.floor(samplesPerElement)), ne = body.nodes - 1;
  const count = ne * spe + 1;
  const positions = new Float32Array(3 * count), tangents = new Float32Array(3 * count);
  const ry = beam ? new Float32Array(3 * count) : null, rz = beam ? new Float32Array(3 * count) : null;
  const p = [0, 0, 0], t = [0, 0, 0], y = [0, 0, 0], z = [0, 0, 0];
  for (let i = 0; i < count; ++i) {
    const e = Math.min(Math.floor(i / spe), ne - 1);
    curveAt(body, q, e, (i - e * spe) / spe, p, 0, t, 0, beam ? y : null, beam ? z : null, 0);
    positions.set(p, 3 * i);
    tangents.set(t, 3 * i);
    if (beam) {
      ry.set(y, 3 * i);
      rz.set(z, 3 * i);
    }
  }
  return { positions, tangents, ry, rz, count };
}

/**
 * A grid of points on a plate's mid-surface in frame q, u running fastest (point j nu + i):
 * - ANCF plate: samplesPerElement intervals per element along u and v, so
 *   nu = elements_u * samplesPerElement + 1 points along u (likewise nv); with `normals`, also
 *   the bilinear director r_z at each point;
 * - modal plate: its deformed display nodes on the scene's `grid`;
 * - rigid plate: its four corners (grid [2, 2]).
 * nu and nv here count points, not elements.
 * @returns {{positions: Float32Array, nu: number, nv: number, directors?: Float32Array}}
 */
export function sampleSurface(body, q, samplesPerElement = 4, { normals = false } = {}) {
  if (body.drawing === 'adini-surface') {
    const spe = Math.max(1, Math.floor(samplesPerElement));
    const neu = body.grid[0] - 1, nev = body.grid[1] - 1;
    const nu = neu * spe + 1, nv = nev * spe + 1;
    const positions = new Float32Array(3 * nu * nv);
    const directors = normals ? new Float32Array(3 * nu * nv) : undefined;
    const p = [0, 0, 0];
    const extras = normals ? { rx: [0, 0, 0], ry: [0, 0, 0], rz: [0, 0, 0] } : null;
    for (let j = 0; j < nv; ++j) {
      const je = Math.min(Math.floor(j / spe), nev - 1), eta = (2 * (j - je * spe)) / spe - 1;
      for (let i = 0; i < nu; ++i) {
        const ie = Math.min(Math.floor(i / spe), neu - 1), xi = (2 * (i - ie * spe)) / spe - 1;
        plateAt(body, q, ie, je, xi, eta, p, 0, extras);
        positions.set(p, 3 * (j * nu + i));
        if (normals) directors.set(extras.rz, 3 * (j * nu + i));
      }
    }
    return normals ? { positions, nu, nv, directors } : { positions, nu, nv };
  }
  if (body.pose && Array.isArray(body.nodes) && body.grid) {
    return { positions: framedNodes(body, q), nu: body.grid[0], nv: body.grid[1] };
  }
  throw new Error(`sampleSurface: body '${body.name}' (${body.drawing}) is not a surface`);
}

// The 3D view: three.js scene, orbit controls, ground grid and axes, and one drawable per
// body of the scene message (docs/streaming.md), updated from each frame's coordinates with
// the element's own shape functions (shapes.js): ANCF beams and cables as tubes along the
// interpolated centreline, plates as surfaces, modal bodies as their FE mesh deformed by the
// modal coordinates, rigid bodies as their shapes; and a marker per joint (joints.js).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import * as S from './shapes.js';
import { JointMarkers, MARKER_SHARE } from './joints.js';
import { distinctColour, attachmentPointsOf, sceneSize, stickFigure } from './sticks.js';
import { CurveSampler, SurfaceSampler } from './lod.js';

// Colours per formulation; one the table does not name is drawn grey.
export const FORMULATION_COLOURS = {
  rigid: 0x8a8f98, modal: 0x2f6fd6, 'ancf-cable': 0xe07b00, 'ancf-beam': 0xc62828,
  'ancf-plate': 0x43a047,
};

const RING = 10;  // vertices around a circular tube section
const LOD_INTERVAL_MS = 200;  // the level of detail is picked again at most this often

function colourOf(f) { return FORMULATION_COLOURS[f] ?? 0x777777; }

// Section half-sizes for display: the real section, but at least 1/150 of the body's length
// so that slender bodies stay visible.
function halfSizes(body) {
  const L = body.length ?? 1;
  const min = L / 300;
  const s = body.section ?? { shape: 'circle', diameter: L / 100 };
  if (s.shape === 'rectangle') return { w: Math.max(s.width / 2, min), h: Math.max(s.height / 2, min), round: false };
  const r = Math.max((s.diameter ?? L / 100) / 2, min);
  return { w: r, h: r, round: true };
}

// Scratch vectors of Tube.update (no allocation per frame).
const T_ = new THREE.Vector3(), N_ = new THREE.Vector3(), B_ = new THREE.Vector3();
const U_ = new THREE.Vector3();
const colour_ = new THREE.Color();

// Attribute `name` of geometry g marked for upload of its first `count` floats only.
function markUpdated(g, name, count) {
  const attr = g.attributes[name];
  attr.clearUpdateRanges();
  attr.addUpdateRange(0, count);
  attr.needsUpdate = true;
}

// The bounding box and sphere of the first n points of pos, into g's (three's culling, and
// fit's box), without the unused tail of the preallocated arrays.
function boundPrefix(g, pos, n) {
  let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
  for (let i = 0; i < 3 * n; i += 3) {
    const x = pos[i], y = pos[i + 1], z = pos[i + 2];
    if (x < x0) x0 = x;
    if (x > x1) x1 = x;
    if (y < y0) y0 = y;
    if (y > y1) y1 = y;
    if (z < z0) z0 = z;
    if (z > z1) z1 = z;
  }
  g.boundingBox ??= new THREE.Box3();
  if (n > 0) {
    g.boundingBox.min.set(x0, y0, z0);
    g.boundingBox.max.set(x1, y1, z1);
  } else g.boundingBox.makeEmpty();
  g.boundingSphere ??= new THREE.Sphere();
  const c = g.boundingSphere.center.set((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
  let r2 = 0;
  for (let i = 0; i < 3 * n; i += 3) {
    const dx = pos[i] - c.x, dy = pos[i + 1] - c.y, dz = pos[i + 2] - c.z;
    r2 = Math.max(r2, dx * dx + dy * dy + dz * dz);
  }
  g.boundingSphere.radius = n > 0 ? Math.sqrt(r2) : 0;
}

// A tube along up to `capacity` centreline points: every array allocated once for the
// capacity, the first n points drawn (a prefix of the index: setDrawRange), positions and
// normals rewritten in place per frame.
class Tube {
  constructor(capacity, half, material) {
    this.capacity = capacity;
    this.n = 0;
    this.half = half;
    this.k = half.round ? RING : 4;
    const k = this.k, g = new THREE.BufferGeometry();
    this.pos = new Float32Array(capacity * k * 3);
    this.nor = new Float32Array(capacity * k * 3);
    this.col = new Float32Array(capacity * k * 3);
    g.setAttribute('position', new THREE.BufferAttribute(this.pos, 3).setUsage(THREE.DynamicDrawUsage));
    g.setAttribute('normal', new THREE.BufferAttribute(this.nor, 3).setUsage(THREE.DynamicDrawUsage));
    g.setAttribute('color', new THREE.BufferAttribute(this.col, 3).setUsage(THREE.DynamicDrawUsage));
    const idx = new Uint32Array(Math.max(0, capacity - 1) * k * 6);
    let o = 0;
    for (let i = 0; i + 1 < capacity; ++i)
      for (let j = 0; j < k; ++j) {
        const a = i * k + j, b = i * k + ((j + 1) % k);
        const c = a + k, d = b + k;
        idx[o++] = a; idx[o++] = c; idx[o++] = b;
        idx[o++] = b; idx[o++] = c; idx[o++] = d;
      }
    g.setIndex(new THREE.BufferAttribute(idx, 1));
    // The section's offsets (across, up) and its normals' (an ellipse's gradient; the
    // rectangle's corners as the ellipse through them), once.
    this.cb = new Float32Array(k); this.cn = new Float32Array(k);
    this.gb = new Float32Array(k); this.gn = new Float32Array(k);
    for (let j = 0; j < k; ++j) {
      let cb, cn;
      if (half.round) {
        const ang = (2 * Math.PI * j) / k;
        cb = half.w * Math.cos(ang); cn = half.h * Math.sin(ang);
      } else {
        cb = half.w * (j === 0 || j === 3 ? 1 : -1); cn = half.h * (j < 2 ? 1 : -1);
      }
      const gb = cb / (half.w * half.w), gn = cn / (half.h * half.h), l = Math.hypot(gb, gn);
      this.cb[j] = cb; this.cn[j] = cn; this.gb[j] = gb / l; this.gn[j] = gn / l;
    }
    this.geometry = g;
    this.mesh = new THREE.Mesh(g, material);
    this.plain = null;  // the plain colour the colours hold, or null
    this.setCount(capacity);
  }
  // Draws the first n points (n <= capacity).
  setCount(n) {
    if (n === this.n) return;
    this.n = n;
    this.geometry.setDrawRange(0, Math.max(0, n - 1) * this.k * 6);
    this.plain = null;
  }
  // points: n xyz (n = this.n); ups: optional n xyz (section "up"), else fallbackUp.
  update(points, ups, fallbackUp) {
    const { n, k, pos, nor, cb, cn, gb, gn } = this;
    for (let i = 0; i < n; ++i) {
      const a = Math.max(0, i - 1), b = Math.min(n - 1, i + 1);
      T_.set(points[3 * b] - points[3 * a], points[3 * b + 1] - points[3 * a + 1],
             points[3 * b + 2] - points[3 * a + 2]).normalize();
      if (ups) U_.set(ups[3 * i], ups[3 * i + 1], ups[3 * i + 2]);
      else U_.copy(fallbackUp);
      N_.copy(U_).addScaledVector(T_, -U_.dot(T_));
      // "Up" along the tangent: any direction across it will do.
      if (N_.lengthSq() < 1e-12) N_.set(T_.y, -T_.x, 0);
      if (N_.lengthSq() < 1e-12) N_.set(0, T_.z, -T_.y);
      N_.normalize();
      B_.crossVectors(N_, T_).normalize();  // width direction (up x axis)
      const px = points[3 * i], py = points[3 * i + 1], pz = points[3 * i + 2];
      for (let j = 0; j < k; ++j) {
        const o = 3 * (i * k + j);
        pos[o] = px + cb[j] * B_.x + cn[j] * N_.x;
        pos[o + 1] = py + cb[j] * B_.y + cn[j] * N_.y;
        pos[o + 2] = pz + cb[j] * B_.z + cn[j] * N_.z;
        nor[o] = gb[j] * B_.x + gn[j] * N_.x;
        nor[o + 1] = gb[j] * B_.y + gn[j] * N_.y;
        nor[o + 2] = gb[j] * B_.z + gn[j] * N_.z;
      }
    }
    markUpdated(this.geometry, 'position', 3 * n * k);
    markUpdated(this.geometry, 'normal', 3 * n * k);
    boundPrefix(this.geometry, pos, n * k);
  }
  // Colour every ring by a per-point value in [0, 1] (blue -> red), or the plain colour
  // (written only when it changes).
  colour(values, base) {
    if (!values && this.plain === base) return;
    for (let i = 0; i < this.n; ++i) {
      if (values) colour_.setHSL(0.66 * (1 - Math.min(1, values[i])), 0.85, 0.5);
      else colour_.set(base);
      for (let j = 0; j < this.k; ++j) colour_.toArray(this.col, 3 * (i * this.k + j));
    }
    this.plain = values ? null : base;
    markUpdated(this.geometry, 'color', 3 * this.n * this.k);
  }
}

// A grid surface of up to capacityU x capacityV points, nu x nv of them drawn (u fastest,
// point j nu + i): arrays allocated once, the index rewritten when the grid changes,
// positions and normals (central differences on the grid) rewritten in place per frame.
class Surface {
  constructor(capacityU, capacityV, material) {
    const cap = capacityU * capacityV;
    this.nu = this.nv = 0;
    const g = new THREE.BufferGeometry();
    this.pos = new Float32Array(cap * 3);
    this.nor = new Float32Array(cap * 3);
    this.col = new Float32Array(cap * 3);
    g.setAttribute('position', new THREE.BufferAttribute(this.pos, 3).setUsage(THREE.DynamicDrawUsage));
    g.setAttribute('normal', new THREE.BufferAttribute(this.nor, 3).setUsage(THREE.DynamicDrawUsage));
    g.setAttribute('color', new THREE.BufferAttribute(this.col, 3).setUsage(THREE.DynamicDrawUsage));
    this.idx = new Uint32Array(Math.max(0, capacityU - 1) * Math.max(0, capacityV - 1) * 6);
    g.setIndex(new THREE.BufferAttribute(this.idx, 1).setUsage(THREE.DynamicDrawUsage));
    this.geometry = g;
    this.mesh = new THREE.Mesh(g, material);
    this.plain = null;
    this.setGrid(capacityU, capacityV);
  }
  // Draws an nu x nv grid (nu nv <= the capacity).
  setGrid(nu, nv) {
    if (nu === this.nu && nv === this.nv) return;
    this.nu = nu; this.nv = nv;
    let o = 0;
    for (let j = 0; j + 1 < nv; ++j)
      for (let i = 0; i + 1 < nu; ++i) {
        const a = j * nu + i, b = a + 1, c = a + nu, d = c + 1;
        this.idx[o++] = a; this.idx[o++] = b; this.idx[o++] = c;
        this.idx[o++] = b; this.idx[o++] = d; this.idx[o++] = c;
      }
    this.geometry.index.clearUpdateRanges();
    this.geometry.index.addUpdateRange(0, o);
    this.geometry.index.needsUpdate = true;
    this.geometry.setDrawRange(0, o);
    this.plain = null;
  }
  // The grid's positions (already in this.pos when points is null) and their normals.
  update(points) {
    const { nu, nv, pos, nor } = this, n = nu * nv;
    if (points) pos.set(points.subarray(0, 3 * n));
    for (let j = 0; j < nv; ++j) {
      const j0 = Math.max(0, j - 1), j1 = Math.min(nv - 1, j + 1);
      for (let i = 0; i < nu; ++i) {
        const i0 = Math.max(0, i - 1), i1 = Math.min(nu - 1, i + 1);
        const a = 3 * (j * nu + i0), b = 3 * (j * nu + i1), c = 3 * (j0 * nu + i), d = 3 * (j1 * nu + i);
        const ux = pos[b] - pos[a], uy = pos[b + 1] - pos[a + 1], uz = pos[b + 2] - pos[a + 2];
        const vx = pos[d] - pos[c], vy = pos[d + 1] - pos[c + 1], vz = pos[d + 2] - pos[c + 2];
        let nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
        const l = Math.hypot(nx, ny, nz);
        if (l > 0) { nx /= l; ny /= l; nz /= l; } else { nx = 0; ny = 0; nz = 1; }
        const o = 3 * (j * nu + i);
        nor[o] = nx; nor[o + 1] = ny; nor[o + 2] = nz;
      }
    }
    markUpdated(this.geometry, 'position', 3 * n);
    markUpdated(this.geometry, 'normal', 3 * n);
    boundPrefix(this.geometry, pos, n);
  }
  colour(values, base) {
    if (!values && this.plain === base) return;
    for (let i = 0; i < this.nu * this.nv; ++i) {
      if (values) colour_.setHSL(0.66 * (1 - Math.min(1, values[i])), 0.85, 0.5);
      else colour_.set(base);
      colour_.toArray(this.col, 3 * i);
    }
    this.plain = values ? null : base;
    markUpdated(this.geometry, 'color', 3 * this.nu * this.nv);
  }
}

// Reference positions, to measure deformation for colouring and scaling.
// Distances of the first n points from ref into out; returns their largest (at least 1e-12).
function distancesInto(points, ref, n, out) {
  let max = 1e-12;
  for (let i = 0; i < n; ++i) {
    out[i] = Math.hypot(points[3 * i] - ref[3 * i], points[3 * i + 1] - ref[3 * i + 1],
                        points[3 * i + 2] - ref[3 * i + 2]);
    if (out[i] > max) max = out[i];
  }
  return max;
}

function distances(points, ref) {
  const n = points.length / 3, d = new Float32Array(n);
  for (let i = 0; i < n; ++i)
    d[i] = Math.hypot(points[3 * i] - ref[3 * i], points[3 * i + 1] - ref[3 * i + 1], points[3 * i + 2] - ref[3 * i + 2]);
  return d;
}

// Renderers that draw on the CPU.
const SOFTWARE_WEBGL = /swiftshader|llvmpipe|softpipe|software/i;

// The browser's WebGL renderer, as it names it (unmasked where it can), from a throwaway
// context; '' when there is none.
function webglRendererName() {
  try {
    const gl = document.createElement('canvas').getContext('webgl2');
    if (!gl) return '';
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const name = `${gl.getParameter(gl.RENDERER)} ${info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : ''}`;
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return name.trim();
  } catch {
    return '';
  }
}

export class Viewer {
  constructor(container) {
    this.container = container;
    // Multisampling doubles the cost of a frame in software WebGL (SwiftShader: measured on
    // a 32x32 plate in the page tests' Chromium, docs/web.md): it is left out there, and kept
    // on a GPU.
    // The page's address can ask for either (?antialias=1 or 0).
    this.webglRenderer = webglRendererName();
    const asked = new URLSearchParams(location.search).get('antialias');
    this.antialias = asked === '1' || (asked !== '0' && !SOFTWARE_WEBGL.test(this.webglRenderer));
    this.renderer = new THREE.WebGLRenderer({ antialias: this.antialias, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xffffff);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 1000);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(3, -4, 2);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 2.4));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(3, -2, 6);
    this.scene.add(sun);
    this.helpers = new THREE.Group();
    this.scene.add(this.helpers);
    this.bodies = new THREE.Group();
    this.scene.add(this.bodies);
    this.joints = new JointMarkers();
    this.scene.add(this.joints.group);
    this.drawables = [];
    this.deformScale = 1;
    this.colourByDeformation = false;
    this.modeAnimation = null;  // {body, mode, amplitude, omega}
    this.renders = 0;
    // Level of detail (updateLod): the view it was picked for, when, and how often.
    this.lodMatrix = new THREE.Matrix4();
    this.lodSize = new THREE.Vector2();
    this.lodKey = new Float64Array(34);
    this.lodAt = -Infinity;
    this.lodDirty = true;
    this.lodPicks = 0;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = this.container.clientWidth || 300, h = this.container.clientHeight || 200;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  clear() {
    for (const d of this.drawables) d.object.traverse?.((o) => { o.geometry?.dispose(); });
    this.bodies.clear();
    this.helpers.clear();
    this.joints.clear();
    this.drawables = [];
    this.reference = null;
    this.lastQ = null;
  }

  // The joint markers (joints.js): {name, type, position, axis, object, ...} per joint of the
  // scene, positions as of the frame shown (read by the browser tests).
  get jointMarkers() { return this.joints.markers; }

  get showJoints() { return this.joints.group.visible; }
  set showJoints(on) { this.joints.group.visible = on; }

  // Builds one drawable per body of the scene message.
  setScene(scene) {
    this.clear();
    this.sceneInfo = scene;
    this.shapeless = 0;  // rigid bodies drawn as stick figures so far (their colours)
    const g = scene.gravity ?? [0, 0, -9.81];
    // "Up" is against gravity (z by default).
    const gn = Math.hypot(...g);
    if (gn > 0) this.camera.up.set(-g[0] / gn, -g[1] / gn, -g[2] / gn);
    for (const body of scene.bodies) {
      const colour = colourOf(body.formulation);
      const material = new THREE.MeshStandardMaterial({
        color: 0xffffff, vertexColors: true, side: THREE.DoubleSide, roughness: 0.6, metalness: 0.1,
      });
      const plain = new THREE.MeshStandardMaterial({ color: colour, roughness: 0.6, metalness: 0.1 });
      const d = { body, colour, kind: null, object: null };
      // By the scene's drawing kind (docs/streaming.md); a body with a frame and no known
      // drawing is drawn by its pose.
      // ANCF bodies at the screen's resolution (lod.js): arrays for the most points they
      // can get, the points picked from the view (pickLod).
      if (body.drawing === 'hermite-curve') {
        d.kind = 'curve';
        d.sampler = new CurveSampler(body);
        const cap = d.sampler.capacity;
        d.points = new Float32Array(3 * cap);
        d.ups = d.sampler.beam ? new Float32Array(3 * cap) : null;
        d.refPoints = new Float32Array(3 * cap);
        d.dist = new Float32Array(cap);
        d.up = new THREE.Vector3(...(body.up ?? [0, 0, 1]));
        d.tube = new Tube(cap, halfSizes(body), material);
        d.object = d.tube.mesh;
      } else if (body.drawing === 'adini-surface') {
        d.kind = 'surface';
        d.sampler = new SurfaceSampler(body);
        const cap = d.sampler.capacityU * d.sampler.capacityV;
        d.surface = new Surface(d.sampler.capacityU, d.sampler.capacityV, material);
        d.points = d.surface.pos;  // evaluated in place
        d.refPoints = new Float32Array(3 * cap);
        d.dist = new Float32Array(cap);
        d.object = d.surface.mesh;
      } else if (body.drawing === 'modal-mesh') {
        if (body.grid) {
          d.kind = 'modal-surface';
          d.surface = new Surface(body.grid[0], body.grid[1], material);
          d.object = d.surface.mesh;
        } else {
          d.kind = 'modal-curve';
          d.order = body.line ?? body.nodes.map((_, i) => i);
          d.tube = new Tube(d.order.length, halfSizes(body), material);
          d.object = d.tube.mesh;
        }
      } else if (body.pose) {
        d.kind = 'rigid';
        d.object = this.rigidObject(body, plain);
      } else {
        continue;  // a drawing this page does not know, without a frame to place it by
      }
      d.object.name = body.name;
      this.bodies.add(d.object);
      this.drawables.push(d);
    }
    this.joints.setScene(scene);
  }

  // A rigid body's display object in body axes (placed by its pose each frame).
  rigidObject(body, material) {
    const group = new THREE.Group();
    let geometry = null;
    const s = body.shape;
    if (body.kind === 'rigid') {
      if (s?.type === 'sphere') geometry = new THREE.SphereGeometry(s.radius, 24, 16);
      else if (s?.type === 'box') geometry = new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
      else if (s?.type === 'cylinder') {
        geometry = new THREE.CylinderGeometry(s.radius, s.radius, s.length, 24);
        geometry.rotateX(Math.PI / 2);  // three's cylinders run along y; ours along body z
      } else {
        // No shape: a stick figure to its joint points, in a colour of its own (sticks.js).
        const own = new THREE.MeshStandardMaterial({ color: distinctColour(this.shapeless++),
                                                     roughness: 0.6, metalness: 0.1 });
        group.add(stickFigure(attachmentPointsOf(body.name, this.sceneInfo), sceneSize(this.sceneInfo), own));
        return group;
      }
      group.add(new THREE.Mesh(geometry, material));
    } else if (body.kind === 'beam') {
      const [a, b] = body.nodes;
      const len = Math.hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
      const h = halfSizes(body);
      const box = new THREE.BoxGeometry(len, 2 * h.w, 2 * h.h);  // body x along the beam
      box.translate((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2);
      group.add(new THREE.Mesh(box, material));
    } else {
      const p = body.nodes;  // corners o, o+u, o+v, o+u+v in body axes
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(p.flat()), 3));
      g.setIndex([0, 1, 2, 1, 3, 2]);
      g.computeVertexNormals();
      group.add(new THREE.Mesh(g, new THREE.MeshStandardMaterial({ color: material.color, side: THREE.DoubleSide })));
    }
    return group;
  }

  // Draws frame q (Float32Array) of the current scene.
  setFrame(q, t = 0) {
    if (!this.sceneInfo) return;
    if (!this.reference) this.reference = Float32Array.from(q);
    this.lastQ = q;
    const scale = this.deformScale;
    // Scaled or animated coordinates go into one scratch copy of q (each body changes only
    // its own), made once per frame when needed.
    if (this.scratchQ?.length !== q.length) this.scratchQ = new Float32Array(q.length);
    let copied = false;
    // Deformation scaling: q' = q_ref_rigid + scale * (q - ...) is formulation-specific:
    // modal bodies scale their modal coordinates, ANCF bodies their nodal displacement from
    // the first frame.
    for (const d of this.drawables) {
      const b = d.body;
      if (d.kind === 'rigid') {
        const r = b.pose.position, p = b.pose.quaternion;
        d.object.position.set(q[r], q[r + 1], q[r + 2]);
        d.object.quaternion.set(q[p + 1], q[p + 2], q[p + 3], q[p]);
        continue;
      }
      let qq = q;
      if (d.kind.startsWith('modal')) {
        if (scale !== 1 || (this.modeAnimation && this.modeAnimation.body === b.name)) {
          if (!copied) { this.scratchQ.set(q); copied = true; }
          qq = this.scratchQ;
          const m = b.modal_coordinates;
          for (let k = 0; k < b.modes; ++k) qq[m + k] *= scale;
          const a = this.modeAnimation;
          if (a && a.body === b.name) {
            for (let k = 0; k < b.modes; ++k) qq[m + k] = 0;
            qq[m + a.mode] = a.amplitude * Math.sin(a.omega * performance.now() / 1000);
          }
        }
      } else if (scale !== 1) {
        if (!copied) { this.scratchQ.set(q); copied = true; }
        qq = this.scratchQ;
        for (let i = b.offset; i < b.offset + b.size; ++i)
          qq[i] = this.reference[i] + scale * (q[i] - this.reference[i]);
      }
      if (d.sampler) {
        // ANCF: the picked points evaluated in place (no allocation).
        if (!d.sampler.count) this.pickLod(d, qq);
        if (d.tube) {
          // The beam's section turns with its height director r_z; a cable's keeps `up`.
          d.sampler.evaluate(qq, d.points, d.ups);
          d.tube.update(d.points, d.ups, d.up);
        } else {
          d.sampler.evaluate(qq, d.points);
          d.surface.update(null);
        }
        const target = d.tube ?? d.surface;
        if (this.colourByDeformation) {
          const n = d.tube ? d.tube.n : d.surface.nu * d.surface.nv;
          const max = distancesInto(d.points, d.refPoints, n, d.dist);
          for (let i = 0; i < n; ++i) d.dist[i] /= max;
          target.colour(d.dist, d.colour);
        } else target.colour(null, d.colour);
        continue;
      }
      // Modal bodies: their FE display nodes (few), deformed by the modal coordinates.
      let points, ref;
      const order = d.kind === 'modal-curve' ? d.order : b.nodes.map((_, i) => i);
      points = new Float32Array(order.length * 3);
      order.forEach((node, i) => points.set(S.modalPoint(b, qq, node), 3 * i));
      if (this.colourByDeformation) {
        // Deformation of a modal body: its elastic displacement Phi a (frame motion removed).
        ref = new Float32Array(points.length);
        const rigidQ = Float32Array.from(qq);
        for (let k = 0; k < b.modes; ++k) rigidQ[b.modal_coordinates + k] = 0;
        order.forEach((node, i) => ref.set(S.modalPoint(b, rigidQ, node), 3 * i));
      }
      if (d.tube) {
        const up = b.up ? S.rotate(S.bodyPose(b, qq).R, b.up) : [0, 0, 1];
        d.tube.update(points, null, new THREE.Vector3(...up));
      } else d.surface.update(points);
      const target = d.tube ?? d.surface;
      if (ref) {
        const dist = distances(points, ref);
        const max = dist.reduce((m, x) => Math.max(m, x), 1e-12);  // no spread: long meshes
        target.colour(dist.map((x) => x / max), d.colour);
      } else target.colour(null, d.colour);
    }
    // The joints follow the bodies as drawn: ANCF displacements scaled as above.
    let drawn = q;
    if (scale !== 1) {
      if (this.drawnQ?.length !== q.length) this.drawnQ = new Float32Array(q.length);
      drawn = this.drawnQ;
      drawn.set(q);
      for (const d of this.drawables) {
        if (d.kind !== 'curve' && d.kind !== 'surface') continue;
        for (let i = d.body.offset; i < d.body.offset + d.body.size; ++i)
          drawn[i] = this.reference[i] + scale * (q[i] - this.reference[i]);
      }
    }
    this.joints.update(drawn);
    this.t = t;
  }

  // Fits the camera to the bodies and sizes the ground grid.
  fit() {
    const box = new THREE.Box3().setFromObject(this.bodies);
    if (box.isEmpty()) return;
    const c = box.getCenter(new THREE.Vector3());
    const size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.1);
    this.joints.setSize(MARKER_SHARE * (box.getSize(new THREE.Vector3()).length() || size));
    this.helpers.clear();
    const up = this.camera.up.clone();
    const grid = new THREE.GridHelper(2 * size, 20, 0xaaaaaa, 0xdddddd);
    grid.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), up);
    grid.position.copy(c).addScaledVector(up, -up.dot(c) + Math.min(up.dot(box.min), 0));
    this.helpers.add(grid);
    this.helpers.add(new THREE.AxesHelper(size / 4));
    const dir = new THREE.Vector3(0.6, -1, 0.5).normalize();
    if (Math.abs(up.z) < 0.9) dir.set(0.6, 0.5, -1).normalize();
    this.camera.position.copy(c).addScaledVector(dir, 1.6 * size);  // room for the motion
    this.camera.near = size / 1000;
    this.camera.far = size * 100;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(c);
    this.controls.update();
    this.lodAt = -Infinity;  // the fitted view's level of detail at the next render
  }

  // The view for picking the level of detail (lod.js): world to clip and the drawing
  // buffer's size in pixels.
  lodCamera() {
    this.camera.updateMatrixWorld();
    this.lodMatrix.multiplyMatrices(this.camera.projectionMatrix, this.camera.matrixWorldInverse);
    this.renderer.getDrawingBufferSize(this.lodSize);
    return { m: this.lodMatrix.elements, width: this.lodSize.x, height: this.lodSize.y };
  }

  // Picks drawable d's points for the view from the node positions in q; the reference's
  // points (colour by deformation) with them.
  pickLod(d, q, camera = this.lodCamera()) {
    d.sampler.pick(camera, q);
    if (d.tube) {
      d.tube.setCount(d.sampler.count);
      d.sampler.evaluate(this.reference ?? q, d.refPoints, null);
    } else {
      d.surface.setGrid(d.sampler.nu, d.sampler.nv);
      d.sampler.evaluate(this.reference ?? q, d.refPoints);
    }
    ++this.lodPicks;
  }

  // Picks the level of detail again when the view has changed (camera moved or zoomed, canvas
  // resized; at most every LOD_INTERVAL_MS while it keeps changing, and once more when it
  // stops), and redraws the frame shown with it.
  updateLod() {
    if (!this.lastQ || !this.drawables.some((d) => d.sampler)) return;
    this.camera.updateMatrixWorld();
    this.renderer.getDrawingBufferSize(this.lodSize);
    const key = this.lodKey, w = this.camera.matrixWorld.elements, p = this.camera.projectionMatrix.elements;
    let changed = key[32] !== this.lodSize.x || key[33] !== this.lodSize.y;
    for (let i = 0; i < 16 && !changed; ++i) changed = key[i] !== w[i] || key[16 + i] !== p[i];
    if (changed) {
      key.set(w, 0); key.set(p, 16); key[32] = this.lodSize.x; key[33] = this.lodSize.y;
      this.lodDirty = true;
    }
    const now = performance.now();
    if (!this.lodDirty || now - this.lodAt < LOD_INTERVAL_MS) return;
    this.lodDirty = false;
    this.lodAt = now;
    const camera = this.lodCamera();
    for (const d of this.drawables) if (d.sampler) this.pickLod(d, this.lastQ, camera);
    this.setFrame(this.lastQ, this.t);
  }

  render() {
    this.controls.update();
    this.updateLod();
    this.renderer.render(this.scene, this.camera);
    ++this.renders;
  }

  // Pixels of body `name` in view, not hidden by another body (for tests): the body drawn
  // in unlit pure red, everything else as it is, and the red pixels counted.
  visiblePixels(name) {
    const d = this.drawables.find((x) => x.body.name === name);
    if (!d) return 0;
    const red = new THREE.MeshBasicMaterial({ color: 0xff0000 });
    const saved = [];
    d.object.traverse((o) => { if (o.isMesh) { saved.push([o, o.material]); o.material = red; } });
    this.render();
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    for (const [o, m] of saved) o.material = m;
    red.dispose();
    this.render();
    let n = 0;
    for (let i = 0; i < px.length; i += 4) if (px[i] > 230 && px[i + 1] < 40 && px[i + 2] < 40) ++n;
    return n;
  }

  // Colours of the bodies' own materials, by body; with `sticksOnly`, of the bodies drawn as
  // stick figures only (sticks.js; the legend shows those).
  bodyColours(sticksOnly = false) {
    const out = {};
    for (const d of this.drawables) {
      if (sticksOnly && !d.object.getObjectByName('stick-figure')) continue;
      let c = null;
      d.object.traverse((o) => { if (c === null && o.isMesh && o.material?.color) c = o.material.color.getHex(); });
      out[d.body.name] = c;
    }
    return out;
  }

  // Share of canvas pixels that are not the background, and how many colours (for tests).
  pixelStats() {
    this.render();
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let drawn = 0;
    const colours = new Set();
    for (let i = 0; i < px.length; i += 4) {
      if (px[i] < 250 || px[i + 1] < 250 || px[i + 2] < 250) ++drawn;
      if (i % 64 === 0) colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
    }
    return { width: w, height: h, drawn: drawn / (w * h), colours: colours.size };
  }
}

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

// Colours per formulation; one the table does not name is drawn grey.
export const FORMULATION_COLOURS = {
  rigid: 0x8a8f98, modal: 0x2f6fd6, 'ancf-cable': 0xe07b00, 'ancf-beam': 0xc62828,
  'ancf-plate': 0x43a047,
};

const RING = 10;  // vertices around a circular tube section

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

// A tube with fixed topology along n centreline points: positions rewritten per frame.
class Tube {
  constructor(n, half, material) {
    this.n = n;
    this.half = half;
    this.k = half.round ? RING : 4;
    const g = new THREE.BufferGeometry();
    this.pos = new Float32Array(n * this.k * 3);
    this.col = new Float32Array(n * this.k * 3);
    g.setAttribute('position', new THREE.BufferAttribute(this.pos, 3));
    g.setAttribute('color', new THREE.BufferAttribute(this.col, 3));
    const idx = [];
    for (let i = 0; i + 1 < n; ++i)
      for (let j = 0; j < this.k; ++j) {
        const a = i * this.k + j, b = i * this.k + ((j + 1) % this.k);
        const c = a + this.k, d = b + this.k;
        idx.push(a, c, b, b, c, d);
      }
    g.setIndex(idx);
    this.geometry = g;
    this.mesh = new THREE.Mesh(g, material);
  }
  // points: Float32Array of n xyz; ups: optional Float32Array of n xyz (section "up").
  update(points, ups, fallbackUp) {
    const T = new THREE.Vector3(), N = new THREE.Vector3(), B = new THREE.Vector3();
    const P = new THREE.Vector3(), U = new THREE.Vector3();
    const { n, k, half } = this;
    for (let i = 0; i < n; ++i) {
      const a = Math.max(0, i - 1), b = Math.min(n - 1, i + 1);
      T.set(points[3 * b] - points[3 * a], points[3 * b + 1] - points[3 * a + 1],
            points[3 * b + 2] - points[3 * a + 2]).normalize();
      if (ups) U.set(ups[3 * i], ups[3 * i + 1], ups[3 * i + 2]);
      else U.copy(fallbackUp);
      N.copy(U).addScaledVector(T, -U.dot(T));
      // "Up" along the tangent: any direction across it will do.
      if (N.lengthSq() < 1e-12) N.set(T.y, -T.x, 0);
      if (N.lengthSq() < 1e-12) N.set(0, T.z, -T.y);
      N.normalize();
      B.crossVectors(N, T).normalize();  // width direction (up x axis)
      P.set(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
      for (let j = 0; j < k; ++j) {
        let cb, cn;
        if (half.round) {
          const ang = (2 * Math.PI * j) / k;
          cb = half.w * Math.cos(ang); cn = half.h * Math.sin(ang);
        } else {
          cb = half.w * (j === 0 || j === 3 ? 1 : -1); cn = half.h * (j < 2 ? 1 : -1);
        }
        const o = 3 * (i * k + j);
        this.pos[o] = P.x + cb * B.x + cn * N.x;
        this.pos[o + 1] = P.y + cb * B.y + cn * N.y;
        this.pos[o + 2] = P.z + cb * B.z + cn * N.z;
      }
    }
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.computeVertexNormals();
    this.geometry.computeBoundingSphere();
  }
  // Colour every ring by a per-point value in [0, 1] (blue -> red), or the plain colour.
  colour(values, base) {
    const c = new THREE.Color();
    for (let i = 0; i < this.n; ++i) {
      if (values) c.setHSL(0.66 * (1 - Math.min(1, values[i])), 0.85, 0.5);
      else c.set(base);
      for (let j = 0; j < this.k; ++j) c.toArray(this.col, 3 * (i * this.k + j));
    }
    this.geometry.attributes.color.needsUpdate = true;
  }
}

// A grid surface of nu x nv points: positions rewritten per frame.
class Surface {
  constructor(nu, nv, material) {
    this.nu = nu; this.nv = nv;
    const g = new THREE.BufferGeometry();
    this.pos = new Float32Array(nu * nv * 3);
    this.col = new Float32Array(nu * nv * 3);
    g.setAttribute('position', new THREE.BufferAttribute(this.pos, 3));
    g.setAttribute('color', new THREE.BufferAttribute(this.col, 3));
    const idx = [];
    for (let j = 0; j + 1 < nv; ++j)
      for (let i = 0; i + 1 < nu; ++i) {
        const a = j * nu + i, b = a + 1, c = a + nu, d = c + 1;
        idx.push(a, b, c, b, d, c);
      }
    g.setIndex(idx);
    this.geometry = g;
    this.mesh = new THREE.Mesh(g, material);
  }
  update(points) {
    this.pos.set(points.subarray(0, this.pos.length));
    this.geometry.attributes.position.needsUpdate = true;
    this.geometry.computeVertexNormals();
    this.geometry.computeBoundingSphere();
  }
  colour(values, base) {
    const c = new THREE.Color();
    for (let i = 0; i < this.nu * this.nv; ++i) {
      if (values) c.setHSL(0.66 * (1 - Math.min(1, values[i])), 0.85, 0.5);
      else c.set(base);
      c.toArray(this.col, 3 * i);
    }
    this.geometry.attributes.color.needsUpdate = true;
  }
}

// Reference positions, to measure deformation for colouring and scaling.
function distances(points, ref) {
  const n = points.length / 3, d = new Float32Array(n);
  for (let i = 0; i < n; ++i)
    d[i] = Math.hypot(points[3 * i] - ref[3 * i], points[3 * i + 1] - ref[3 * i + 1], points[3 * i + 2] - ref[3 * i + 2]);
  return d;
}

export class Viewer {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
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
      if (body.drawing === 'hermite-curve') {
        d.kind = 'curve';
        d.samples = 8;
        const n = (body.nodes - 1) * d.samples + 1;
        d.tube = new Tube(n, halfSizes(body), material);
        d.object = d.tube.mesh;
      } else if (body.drawing === 'adini-surface') {
        d.kind = 'surface';
        d.samples = 6;
        d.surface = new Surface((body.grid[0] - 1) * d.samples + 1, (body.grid[1] - 1) * d.samples + 1, material);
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
    const scale = this.deformScale;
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
          qq = Float32Array.from(q);
          const m = b.modal_coordinates;
          for (let k = 0; k < b.modes; ++k) qq[m + k] *= scale;
          const a = this.modeAnimation;
          if (a && a.body === b.name) {
            for (let k = 0; k < b.modes; ++k) qq[m + k] = 0;
            qq[m + a.mode] = a.amplitude * Math.sin(a.omega * performance.now() / 1000);
          }
        }
      } else if (scale !== 1) {
        qq = Float32Array.from(q);
        for (let i = b.offset; i < b.offset + b.size; ++i)
          qq[i] = this.reference[i] + scale * (q[i] - this.reference[i]);
      }
      let points, ref;
      if (d.kind === 'curve') {
        // The beam's section turns with its height director r_z; a cable's keeps the up vector.
        const c = S.sampleCurveFrames(b, qq, d.samples);
        points = c.positions;
        ref = this.colourByDeformation ? S.sampleCurve(b, this.reference, d.samples) : null;
        d.tube.update(points, c.rz, new THREE.Vector3(...(b.up ?? [0, 0, 1])));
      } else if (d.kind === 'surface') {
        points = S.sampleSurface(b, qq, d.samples).positions;
        ref = this.colourByDeformation ? S.sampleSurface(b, this.reference, d.samples).positions : null;
        d.surface.update(points);
      } else {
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
      }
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
      drawn = Float32Array.from(q);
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
  }

  render() {
    this.controls.update();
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

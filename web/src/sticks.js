// Default drawing of a rigid body that has no shape (docs/web.md, "Default drawings"): a stick
// figure from its centre of mass (the frame origin) to each point a joint holds it by or a
// force element acts at, with a ball at the centre of mass. Sizes are shares of the scene's
// size, and every such body gets a colour of its own, so that a mechanism written without
// shapes (Andrews' squeezer) shows its links apart instead of as overlapping balls.
import * as THREE from 'three';

// Stick radius and centre-of-mass ball radius as shares of the scene's size.
export const STICK_SHARE = 0.005;
export const BALL_SHARE = 0.012;

/** The sides [body, side] of the scene's joints and force elements (docs/streaming.md). */
function sidesOf(scene) {
  const sides = [];
  for (const j of scene.joints ?? []) sides.push([j.a, j.at_a], [j.b, j.at_b]);
  for (const f of scene.forces ?? []) {
    if (f.at) sides.push([f.body, f.at]);
    else sides.push([f.a, f.at_a], [f.b, f.at_b]);
  }
  return sides;
}

/**
 * The points (body axes) by which the scene's joints hold body `name` and at which its force
 * elements act on it, without repeats.
 */
export function attachmentPointsOf(name, scene) {
  const points = [];
  const seen = new Set();
  for (const [body, side] of sidesOf(scene)) {
    if (body !== name || !side?.local) continue;
    const key = side.local.map((x) => x.toFixed(9)).join(',');
    if (seen.has(key)) continue;
    seen.add(key);
    points.push(side.local.slice());
  }
  return points;
}

/** The scene's size (m): the diagonal of the box around its joints' and forces' points at t = 0. */
export function sceneSize(scene) {
  const box = new THREE.Box3();
  const add = (p) => { if (p) box.expandByPoint(new THREE.Vector3(...p)); };
  for (const j of scene.joints ?? []) add(j.position);
  for (const f of scene.forces ?? []) { add(f.position); add(f.position_b); }
  const d = box.isEmpty() ? 0 : box.getSize(new THREE.Vector3()).length();
  return d > 0 ? d : 1;
}

/** Colour k of a sequence of well separated hues (golden-angle steps). */
export function distinctColour(k) {
  return new THREE.Color().setHSL((0.08 + 0.381966 * k) % 1, 0.65, 0.45);
}

/**
 * The stick figure in body axes: a ball at the origin and a stick to each point.
 * @returns {THREE.Group}
 */
export function stickFigure(points, size, material) {
  const group = new THREE.Group();
  group.name = 'stick-figure';
  const r = STICK_SHARE * size;
  group.add(new THREE.Mesh(new THREE.SphereGeometry(BALL_SHARE * size, 16, 12), material));
  const y = new THREE.Vector3(0, 1, 0);
  for (const p of points) {
    const to = new THREE.Vector3(...p);
    const len = to.length();
    if (!(len > 1e-9)) continue;
    const g = new THREE.CylinderGeometry(r, r, len, 10);  // along y, centred
    g.applyQuaternion(new THREE.Quaternion().setFromUnitVectors(y, to.clone().divideScalar(len)));
    g.translate(to.x / 2, to.y / 2, to.z / 2);
    const stick = new THREE.Mesh(g, material);
    stick.name = 'stick';
    group.add(stick);
  }
  return group;
}

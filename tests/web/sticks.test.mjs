// web/src/sticks.js in Node: the default drawing of a rigid body without a shape. References
// are built by hand: a link held at two points, whose sticks must run from its centre of mass
// to exactly those points, and a scene whose size is known.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as THREE from '../../web/node_modules/three/build/three.module.js';

import { BALL_SHARE, STICK_SHARE, distinctColour, attachmentPointsOf, sceneSize, stickFigure }
  from '../../web/src/sticks.js';

const scene = {
  bodies: [{ name: 'crank' }, { name: 'rod' }],
  joints: [
    { name: 'j1', a: 'crank', b: 'ground', position: [0, 0, 0], at_a: { local: [-0.01, 0, 0] }, at_b: { world: [0, 0, 0] } },
    { name: 'j2', a: 'rod', b: 'crank', position: [0.03, 0.04, 0],
      at_a: { local: [-0.02, 0, 0] }, at_b: { local: [0.02, 0.005, 0] } },
    // The same point of the crank again (a second joint there): one stick.
    { name: 'j3', a: 'crank', b: 'ground', position: [0.03, 0.04, 0], at_a: { local: [0.02, 0.005, 0] },
      at_b: { world: [0.03, 0.04, 0] } },
  ],
};

test('a body\'s joint points come from both sides of its joints, each once', () => {
  assert.deepEqual(attachmentPointsOf('crank', scene), [[-0.01, 0, 0], [0.02, 0.005, 0]]);
  assert.deepEqual(attachmentPointsOf('rod', scene), [[-0.02, 0, 0]]);
  assert.deepEqual(attachmentPointsOf('ground', scene), []);
});

test('force elements add their points: a spring\'s two ends and a point force\'s point', () => {
  // The crank's two joint points plus a spring from it to the rod and a force on the rod.
  const withForces = { ...scene, forces: [
    { name: 's', type: 'spring_damper', a: 'crank', b: 'rod', position: [0.01, 0, 0], position_b: [0.06, 0.08, 0],
      at_a: { local: [0.0, 0.01, 0] }, at_b: { local: [0.01, 0, 0] } },
    { name: 'f', type: 'point_force', body: 'rod', position: [0.03, 0.04, 0], at: { local: [-0.02, 0, 0] } },
  ] };
  assert.deepEqual(attachmentPointsOf('crank', withForces), [[-0.01, 0, 0], [0.02, 0.005, 0], [0.0, 0.01, 0]]);
  // The rod's force point is its joint point again: one stick.
  assert.deepEqual(attachmentPointsOf('rod', withForces), [[-0.02, 0, 0], [0.01, 0, 0]]);
  // The spring's far end widens the scene to the 6-8-10 box.
  assert.ok(Math.abs(sceneSize(withForces) - 0.1) < 1e-12);
});

test('the scene size is the diagonal of its joint points, 1 m without any', () => {
  assert.ok(Math.abs(sceneSize(scene) - 0.05) < 1e-12);  // the 3-4-5 box of (0,0,0), (0.03,0.04,0)
  assert.equal(sceneSize({ joints: [] }), 1);
});

test('the sticks run from the centre of mass to each point, sized from the scene', () => {
  const points = attachmentPointsOf('crank', scene);
  const g = stickFigure(points, 0.05, new THREE.MeshBasicMaterial());
  const [ball, ...sticks] = g.children;
  assert.equal(sticks.length, 2);
  ball.geometry.computeBoundingSphere();
  assert.ok(Math.abs(ball.geometry.boundingSphere.radius - BALL_SHARE * 0.05) < 1e-9);
  sticks.forEach((s, i) => {
    // The cylinder's axis ends: its vertices' extreme projections on the direction to p.
    const p = new THREE.Vector3(...points[i]);
    const dir = p.clone().normalize();
    const pos = s.geometry.attributes.position;
    let lo = Infinity, hi = -Infinity, off = 0;
    for (let k = 0; k < pos.count; ++k) {
      const v = new THREE.Vector3().fromBufferAttribute(pos, k);
      const a = v.dot(dir);
      lo = Math.min(lo, a);
      hi = Math.max(hi, a);
      off = Math.max(off, v.clone().sub(dir.clone().multiplyScalar(a)).length());
    }
    assert.ok(Math.abs(lo) < 1e-7, `stick ${i} starts at the centre of mass (${lo})`);
    assert.ok(Math.abs(hi - p.length()) < 1e-7, `stick ${i} ends at its point (${hi} vs ${p.length()})`);
    assert.ok(Math.abs(off - STICK_SHARE * 0.05) < 1e-7, `stick ${i} radius ${off}`);
  });
});

test('seven bodies get seven well separated colours', () => {
  const hues = Array.from({ length: 7 }, (_, k) => distinctColour(k).getHSL({}).h).sort((a, b) => a - b);
  const gaps = hues.map((h, i) => (i ? h - hues[i - 1] : h + 1 - hues[hues.length - 1]));
  assert.ok(Math.min(...gaps) > 0.05, `hue gaps ${gaps.map((x) => x.toFixed(3))}`);
});

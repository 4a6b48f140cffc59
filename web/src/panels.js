// The side panels built from a scene message: the bodies with their formulation's colour (or
// their own, for stick figures),
// the modal bodies' mode buttons (animating a mode shape), and the plottable columns.
import { app, $ } from './app.js';
import { FORMULATION_COLOURS } from './viewer.js';

export function buildLegend(scene) {
  const ul = $('legend');
  ul.innerHTML = '';
  // A body drawn in a colour of its own (a stick figure, sticks.js) shows that colour.
  const drawn = app.viewer?.bodyColours?.(true) ?? {};
  for (const b of scene.bodies) {
    const li = document.createElement('li');
    const sw = document.createElement('span');
    sw.className = 'swatch';
    const colour = drawn[b.name] ?? FORMULATION_COLOURS[b.formulation] ?? 0x777777;
    sw.style.background = '#' + colour.toString(16).padStart(6, '0');
    li.append(sw, `${b.name}: ${b.formulation} (${b.size} coordinates)`);
    ul.append(li);
  }
}

export function buildModes(scene) {
  const viewer = app.viewer;
  const div = $('modes');
  div.innerHTML = '';
  viewer.modeAnimation = null;
  for (const b of scene.bodies) {
    if (b.drawing !== 'modal-mesh' || !b.modes) continue;
    const h = document.createElement('div');
    h.textContent = b.name;
    div.append(h);
    b.frequencies_hz.forEach((f, k) => {
      const btn = document.createElement('button');
      btn.textContent = `mode ${k + 1}: ${f.toPrecision(4)} Hz`;
      btn.onclick = () => {
        const on = viewer.modeAnimation?.body === b.name && viewer.modeAnimation.mode === k;
        div.querySelectorAll('button').forEach((x) => x.classList.remove('active'));
        if (on) { viewer.modeAnimation = null; return; }
        btn.classList.add('active');
        // Amplitude: a tenth of the body's length at the largest nodal displacement.
        let peak = 1e-12;
        for (let i = 0; i < b.phi[k].length; ++i) peak = Math.max(peak, Math.abs(b.phi[k][i]));
        // Shown at one cycle per second whatever its frequency.
        viewer.modeAnimation = { body: b.name, mode: k, amplitude: 0.1 * (b.length ?? 1) / peak,
                                 omega: 2 * Math.PI };
      };
      div.append(btn);
    });
  }
  $('modes-section').hidden = div.children.length === 0;
}

export function buildColumns(scene) {
  const sel = $('column');
  const keep = sel.value;
  sel.innerHTML = '';
  for (const c of scene.columns) sel.append(new Option(c, c));
  if (scene.columns.includes(keep)) sel.value = keep;
}

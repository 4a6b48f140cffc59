// The model editor (CodeMirror): its text, the model's problems listed with their paths (a
// click shows the key in the editor), and one formulation select per beam and plate (the
// server's formulations for its type, app.formulations).
import { EditorView, basicSetup } from 'codemirror';
import { json as jsonLanguage } from '@codemirror/lang-json';
import { app, $ } from './app.js';

let editor = null;

export function createEditor() {
  editor = new EditorView({
    doc: '',
    extensions: [basicSetup, jsonLanguage()],
    parent: $('editor'),
  });
  app.editor = editor;
}

export function editorText() { return editor.state.doc.toString(); }
export function setEditorText(text) {
  editor.dispatch({ changes: { from: 0, to: editor.state.doc.length, insert: text } });
}

export function showErrors(errors) {
  app.errors = errors;
  const ul = $('errors');
  ul.innerHTML = '';
  for (const e of errors) {
    const li = document.createElement('li');
    const code = document.createElement('code');
    code.textContent = e.path || '(model)';
    li.append(code, ': ' + e.message);
    li.title = 'show in the editor';
    li.onclick = () => revealPath(e.path);
    ul.append(li);
  }
}

// Puts the cursor on the key a problem's path ends with ("bodies.ball.mass" -> "mass" inside
// the item named "ball").
function revealPath(path) {
  if (!path) return;
  const text = editorText();
  const parts = path.replace(/\[(\d+)\]/g, '.$1').split('.');
  let from = 0;
  for (const p of parts) {
    const byName = text.indexOf(`"name": "${p}"`, from);
    const byKey = text.indexOf(`"${p}"`, from);
    const at = byName >= 0 && (byKey < 0 || byName <= byKey) ? byName : byKey;
    if (at >= 0) from = at;
  }
  editor.dispatch({ selection: { anchor: from }, scrollIntoView: true });
  editor.focus();
}

// One select per beam and plate: switches its formulation in the editor's JSON.
export function buildFormulationControls() {
  const div = $('formulations');
  div.innerHTML = '';
  let model;
  try { model = JSON.parse(editorText()); } catch { return; }
  for (const b of model.bodies ?? []) {
    if (b.type !== 'beam' && b.type !== 'plate') continue;
    const label = document.createElement('label');
    const sel = document.createElement('select');
    // The formulations the server has for this body type (GET /api/schema, "formulations").
    const types = app.formulations.filter((f) => f.body_types.includes(b.type)).map((f) => f.name);
    for (const t of types) sel.append(new Option(t, t));
    sel.value = b.formulation?.type ?? 'rigid';
    sel.dataset.body = b.name;
    sel.onchange = () => setFormulation(b.name, sel.value);
    label.append(b.name + ' ', sel);
    div.append(label);
  }
  $('formulations-section').hidden = div.children.length === 0;
}

function setFormulation(bodyName, type) {
  let model;
  try { model = JSON.parse(editorText()); } catch (e) { return showErrors([{ path: '', message: 'not JSON: ' + e.message }]); }
  const b = model.bodies.find((x) => x.name === bodyName);
  b.formulation = { ...(b.formulation ?? {}), type };
  setEditorText(JSON.stringify(model, null, 2));
}

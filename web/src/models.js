// The models folder (GET/PUT /api/models): the model list, opening a model in the editor
// (and running it), saving the editor's model (validated by the server) and running it.
import { app, $, api, setStatus } from './app.js';
import { editorText, setEditorText, showErrors, buildFormulationControls } from './editor.js';
import { startRun } from './runs.js';

export async function loadModels() {
  const r = await api('/api/models');
  app.models = r.body ?? [];
  const sel = $('model-select');
  sel.innerHTML = '';
  for (const m of app.models) {
    const o = document.createElement('option');
    o.value = m.name;
    o.textContent = m.name;
    o.title = m.description;
    sel.append(o);
  }
}

export async function selectModel(name) {
  app.model = name;
  $('model-select').value = name;
  const r = await api('/api/models/' + encodeURIComponent(name));
  if (!r.ok) return setStatus(`cannot read ${name}: ${r.body?.error ?? r.status}`, true);
  setEditorText(r.text);  // the file as stored, not re-formatted
  showErrors([]);
  buildFormulationControls();
  await startRun(false);
}

// Saves the editor's model (validated by the server) and runs it.
async function saveAndRun() {
  const r = await api('/api/models/' + encodeURIComponent(app.model), {
    method: 'PUT', headers: { 'Content-Type': 'application/json' }, body: editorText(),
  });
  if (!r.ok) {
    showErrors(r.body?.errors ?? [{ path: '', message: r.body?.error ?? `HTTP ${r.status}` }]);
    setStatus(`not saved: ${(r.body?.errors ?? []).length || 1} problem(s) in the model`, true);
    return false;
  }
  showErrors([]);
  buildFormulationControls();
  await startRun(true);
  return true;
}

export function wireModels() {
  $('run').onclick = () => saveAndRun();
  $('model-select').onchange = () => selectModel($('model-select').value);
}

// The trade-off panel (POST /api/tradeoff, docs/tradeoff.md): the editor's model measured
// over integrators, steps and formulations; progress, verdict, warnings and the plot.
import { app, $, api, withToken } from './app.js';
import { editorText } from './editor.js';
import { isFailure, isFinal } from './status.js';

// "beam=rigid,modal:4; plate=ancf-plate:2x2" -> {beam: [...], plate: [...]}
function parseFormulations(text) {
  const out = {};
  for (const part of text.split(';').map((x) => x.trim()).filter(Boolean)) {
    const eq = part.indexOf('=');
    if (eq <= 0) throw new Error(`formulations: '${part}' is not BODY=F1,F2`);
    out[part.slice(0, eq).trim()] = part.slice(eq + 1).split(',').map((x) => x.trim()).filter(Boolean);
  }
  return out;
}

function toStatus(text, failed = false) {
  $('to-status').textContent = text;
  $('to-status').className = failed ? 'failed' : '';
}

async function startTradeoff() {
  let model;
  try { model = JSON.parse(editorText()); } catch (e) { return toStatus('the model is not JSON: ' + e.message, true); }
  const body = { model, tolerance: Number($('to-tolerance').value) };
  const list = (id) => $(id).value.split(',').map((x) => x.trim()).filter(Boolean);
  if (list('to-integrators').length) body.integrators = list('to-integrators');
  if (list('to-steps').length) body.steps = list('to-steps').map(Number);
  try {
    const f = parseFormulations($('to-formulations').value);
    if (Object.keys(f).length) body.formulations = f;
  } catch (e) { return toStatus(e.message, true); }
  $('to-plot').hidden = true;
  $('to-verdict').textContent = '';
  $('to-warnings').innerHTML = '';
  const r = await api('/api/tradeoff', {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
  });
  if (!r.ok) {
    const errs = r.body?.errors ?? [{ path: '', message: r.body?.error ?? `HTTP ${r.status}` }];
    return toStatus(errs.map((e) => (e.path ? e.path + ': ' : '') + e.message).join('; '), true);
  }
  app.tradeoff = { id: r.body.id, status: 'queued', report: null };
  $('to-cancel').disabled = false;
  $('to-run').disabled = true;
  pollTradeoff(r.body.id);
}

async function pollTradeoff(id) {
  const r = await api('/api/tradeoff/' + id);
  if (!r.ok || app.tradeoff?.id !== id) return;
  const st = r.body;
  app.tradeoff.status = st.status;
  if (!isFinal(st.status)) {
    toStatus(`${st.status}: ${Math.min(st.done + 1, st.total)} of ${st.total} runs${st.running ? ' (' + st.running + ')' : ''}`);
    setTimeout(() => pollTradeoff(id), 300);
    return;
  }
  $('to-cancel').disabled = true;
  $('to-run').disabled = false;
  if (!st.report) {
    const errs = st.errors ?? [];
    return toStatus(`${st.status}: ` + errs.map((e) => e.message).join('; '), isFailure(st.status));
  }
  app.tradeoff.report = st.report;
  const rep = st.report;
  const failed = rep.rows.filter((x) => x.status !== 'ok').length;
  toStatus(`${st.status}: ${rep.rows.length} runs (${failed} failed); reference: ${rep.reference.how}`);
  $('to-verdict').textContent = `within ${rep.tolerance}: ${rep.verdict}`;
  for (const w of rep.warnings) {
    const li = document.createElement('li');
    li.textContent = w;
    $('to-warnings').append(li);
  }
  const img = $('to-plot');
  img.onload = () => { app.tradeoff.plotLoaded = true; };
  img.src = withToken(`/api/tradeoff/${id}/plot.svg`);
  img.hidden = false;
}

export function wireTradeoff() {
  $('to-run').onclick = () => startTradeoff();
  $('to-cancel').onclick = async () => {
    if (app.tradeoff) await api('/api/tradeoff/' + app.tradeoff.id, { method: 'DELETE' });
  };
}

// Runs (POST /api/runs, docs/server.md): starting one (the previous run of the model joins the
// comparison, or is cancelled when another model is opened), polling its status and result.
import { app, api, setStatus } from './app.js';
import { editorText, showErrors } from './editor.js';
import { openStream } from './stream.js';
import { updatePlots } from './plots.js';
import { isFailure, isFinal } from './status.js';

function label(model) {
  const parts = [];
  for (const b of model?.bodies ?? []) if (b.formulation) parts.push(`${b.name}: ${b.formulation.type}`);
  return parts.join(', ') || 'run';
}

export async function startRun(keepHistory) {
  if (app.run && keepHistory) {
    // The run so far joins the comparison; its full result is fetched once it has ended.
    const h = (app.history[app.model] ??= []);
    const entry = { run: app.run, label: app.runLabel, result: app.result };
    h.push(entry);
    if (h.length > 3) h.shift();
    completeHistory(entry);
  } else if (!keepHistory) {
    app.history[app.model] = [];
    // Another model: the previous run is of no more use here.
    if (app.run && !isFinal(app.runStatus?.status))
      api('/api/runs/' + app.run, { method: 'DELETE' });
  }
  if (app.ws) { app.ws.onclose = null; app.ws.close(); }
  app.frames = []; app.cursor = -1; app.result = null; app.scene = null; app.runStatus = null;
  app.stats.framesReceived = 0; app.stats.dropped = 0;
  let model = null;
  try { model = JSON.parse(editorText()); } catch { /* the server says why */ }
  app.runLabel = label(model);
  const r = await api('/api/runs', {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ model: app.model }),
  });
  if (r.status !== 202) {
    const errs = r.body?.errors;
    if (errs) showErrors(errs);
    return setStatus(`cannot run ${app.model}: ${r.body?.error ?? (errs ? errs.length + ' problem(s)' : r.status)}`, true);
  }
  app.run = r.body.id;
  setStatus(`run ${app.run}: queued`);
  openStream();
  pollRun();
}

async function pollRun() {
  const id = app.run;
  for (;;) {
    if (id !== app.run) return;
    const r = await api('/api/runs/' + id);
    if (!r.ok) return setStatus(`run ${id}: ${r.body?.error ?? r.status}`, true);
    const s = r.body;
    app.runStatus = s;
    const pct = Math.round(100 * (s.progress ?? 0));
    const done = isFinal(s.status);
    if (isFailure(s.status)) setStatus(`run ${id} ${s.status}: ${s.error}`, true);
    else setStatus(`run ${id}: ${s.status} ${pct}%  t = ${(+s.t).toPrecision(4)} s, ${s.steps} steps, ` +
                   `CPU ${(+s.cpu_s).toFixed(2)} s` + (s.warnings?.length ? `; ${s.warnings.join('; ')}` : ''));
    await fetchResult(id);
    if (done) return;
    await new Promise((res) => setTimeout(res, 400));
  }
}

async function completeHistory(entry) {
  for (let i = 0; i < 600; ++i) {
    const r = await api('/api/runs/' + entry.run);
    if (!r.ok) return;
    if (isFinal(r.body.status)) {
      const res = await api(`/api/runs/${entry.run}/result`);
      if (res.ok) entry.result = res.body;
      return updatePlots();
    }
    await new Promise((res) => setTimeout(res, 500));
  }
}

async function fetchResult(id) {
  const r = await api(`/api/runs/${id}/result`);
  if (!r.ok || id !== app.run) return;
  app.result = r.body;
  updatePlots();
}

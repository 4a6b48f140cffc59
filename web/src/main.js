// The flexmbd page: wires the modules together. app.js holds the shared state (window.flexmbd,
// read by the browser tests in tests/web); editor.js the model editor; models.js the model
// list and saving; runs.js runs (REST, docs/server.md); stream.js the stream (WebSocket,
// docs/streaming.md); panels.js the side panels; plots.js the plots; playback.js the playback
// controls; tradeoff.js the trade-off panel; render.js the render loop; status.js the job
// statuses; viewer.js and shapes.js the 3D view.
import { app, $, api, setStatus } from './app.js';
import { createEditor } from './editor.js';
import { loadModels, selectModel, wireModels } from './models.js';
import { wirePlots } from './plots.js';
import { wirePlayback } from './playback.js';
import { wireTradeoff } from './tradeoff.js';
import { startRenderLoop } from './render.js';
import { Viewer } from './viewer.js';

window.flexmbd = app;
createEditor();
wirePlayback();
wireModels();
wirePlots();
wireTradeoff();
app.viewer = new Viewer($('view'));

(async () => {
  const c = await api('/api/config');
  if (c.status === 401) {
    return setStatus('this server needs its access token: open the address that flexmbd serve printed (…/?token=…)', true);
  }
  app.config = c.body;
  const schema = await api('/api/schema');
  app.formulations = schema.body?.formulations ?? [];
  await loadModels();
  const params = new URLSearchParams(location.search);
  app.speed = params.get('speed') ?? '1';
  $('speed').value = app.speed;
  const first = params.get('model') ?? app.config.default_model ?? app.models[0]?.name;
  startRenderLoop();
  if (first) await selectModel(first);
})().catch((e) => setStatus('the page failed to start: ' + e.message, true));

// The run's stream (WebSocket, docs/streaming.md): the scene message builds the view, the
// side panels and the plots; binary frames are kept for playback; playback commands go back.
import { app, $, setStatus, withToken } from './app.js';
import { decodeFrame } from './shapes.js';
import { buildLegend, buildModes, buildColumns } from './panels.js';
import { addPlot, removePlot } from './plots.js';

export function openStream() {
  const host = location.hostname || '127.0.0.1';
  const ws = new WebSocket(withToken(`ws://${host}:${app.config.ws_port}/stream?run=${app.run}&speed=${app.speed}`));
  ws.binaryType = 'arraybuffer';
  app.ws = ws;
  ws.onmessage = (ev) => {
    if (typeof ev.data === 'string') return onText(JSON.parse(ev.data));
    const f = decodeFrame(ev.data);
    ++app.stats.framesReceived;
    app.frames.push(f);
    if (app.frames.length > app.maxFrames) app.frames.splice(0, app.frames.length - app.maxFrames);
    app.newFrame = true;
  };
  ws.onerror = () => setStatus('stream error (see the server)', true);
  ws.onclose = () => { $('stream-status').textContent += ' (stream closed)'; };
}

// A playback command (pause, resume, restart, speed) to the server, when the stream is open.
export function send(cmd) { if (app.ws?.readyState === 1) app.ws.send(JSON.stringify(cmd)); }

function onText(m) {
  if (m.type === 'scene') {
    app.scene = m;
    app.viewer.setScene(m);
    buildLegend(m);
    buildModes(m);
    buildColumns(m);
    // Plots of columns this model does not have go; with none left, the first column's.
    for (const p of [...app.plots]) if (!m.columns.includes(p.column)) removePlot(p);
    if (!app.plots.length && m.columns.length) addPlot(m.columns[0]);
    app.needFit = true;
  } else if (m.type === 'dropped') {
    app.stats.dropped = m.total;
    $('stream-status').textContent = `${m.total} frames dropped (the page did not keep up)`;
  } else if (m.type === 'end') {
    $('stream-status').textContent = `stream ended: ${m.sent} frames` + (m.dropped ? `, ${m.dropped} dropped` : '');
  } else if (m.type === 'error') {
    $('stream-status').textContent = 'stream: ' + m.message;
  }
}

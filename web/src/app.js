// The page's shared state, exposed as window.flexmbd for the browser tests (tests/web), and
// the helpers every module uses: $ for elements, api for REST calls (docs/server.md), the
// status line.
export const app = {
  config: null,
  formulations: [],     // GET /api/schema's "formulations": {name, body_types, count_key, drawing}
  models: [],
  model: null,          // selected model name
  run: null,            // current run id
  runStatus: null,
  scene: null,
  frames: [],           // received frames {t, index, q}, for the time slider
  maxFrames: 20000,
  cursor: -1,           // frame shown; -1 = follow the newest
  paused: false,
  speed: '1',
  ws: null,
  stats: { framesReceived: 0, dropped: 0, fps: 0, frameRate: 0 },  // renders: viewer.renders
  plots: [],            // {column, chart, el}
  history: {},          // model -> [{run, label, result}] (earlier runs, for comparison)
  result: null,         // the current run's result columns
  tradeoff: null,       // {id, status, report, plotLoaded}: the last trade-off measured
  errors: [],
};

export const $ = (id) => document.getElementById(id);

// The server's access token, from the page's address (?token=, printed by `flexmbd serve`
// beyond loopback); null when the server needs none.
export const token = new URLSearchParams(location.search).get('token');

// A URL with the token as a query parameter (for the WebSocket and <img> sources).
export function withToken(url) {
  if (!token) return url;
  return url + (url.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(token);
}

export async function api(path, options = {}) {
  if (token) options = { ...options, headers: { ...options.headers, Authorization: 'Bearer ' + token } };
  const r = await fetch(path, options);
  const text = await r.text();
  let body = null;
  try { body = text ? JSON.parse(text) : null; } catch { body = text; }
  return { status: r.status, ok: r.ok, body, text };
}

export function setStatus(text, failed = false) {
  $('status').textContent = text;
  $('status').className = failed ? 'failed' : '';
}

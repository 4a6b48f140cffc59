// server/openapi.json, the OpenAPI 3.1 description of the REST API (docs/server.md, "OpenAPI"):
// valid by a real validator (@seriousme/openapi-schema-validator), served unchanged at
// GET /api/openapi.json, and true to the server: every response the server tests received is
// checked against it. Those responses come from the server's response log: scripts/test runs
// the C++ suite and these tests with FLEXMBD_API_LOG=build/api-log, and every server then
// appends its /api/ responses there (server/rest.cpp, responseLog). Each must match a
// documented path, method and status; its JSON body must validate against the documented
// schema (Ajv, JSON Schema 2020-12, the dialect of OpenAPI 3.1).
// Run: FLEXMBD_API_LOG=build/api-log node --test tests/web/openapi.test.mjs (after the suite)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { isAbsolute, join } from 'node:path';
import { Validator } from '../../web/node_modules/@seriousme/openapi-schema-validator/index.js';
import Ajv2020Module from '../../web/node_modules/ajv/dist/2020.js';
import { root, startServer } from './server.mjs';

const docPath = join(root, 'server/openapi.json');
const doc = JSON.parse(readFileSync(docPath, 'utf8'));
const METHODS = ['get', 'put', 'post', 'delete', 'patch', 'head', 'options'];

test('server/openapi.json is a valid OpenAPI 3.1 document', async () => {
  const result = await new Validator().validate(docPath);
  assert.equal(result.valid, true, JSON.stringify(result.errors, null, 1));
  assert.equal(doc.openapi.slice(0, 3), '3.1');
});

test('GET /api/openapi.json serves the document of the repository', async () => {
  const s = await startServer();
  try {
    const r = await fetch(s.url + 'api/openapi.json');
    assert.equal(r.status, 200);
    assert.match(r.headers.get('content-type'), /^application\/json/);
    assert.deepEqual(await r.json(), doc);
  } finally {
    await s.stop();
  }
});

// The documented operation of a logged response: its path template and method.
const templates = Object.keys(doc.paths).map((p) => ({
  path: p,
  regex: new RegExp('^' + p.replace(/[.]/g, '\\.').replace(/\{[^}]+\}/g, '[^/]+') + '$'),
  literal: !p.includes('{'),
}));
// The document's method of a logged one: HEAD is answered by the GET handler (httplib),
// without a body.
const docMethod = (method) => (method === 'HEAD' ? 'get' : method.toLowerCase());

function operation(method, path) {
  // A literal path wins over a template that also matches it.
  const m = docMethod(method);
  const matches = templates.filter((t) => t.regex.test(path)).sort((a, b) => b.literal - a.literal);
  for (const t of matches) {
    const op = doc.paths[t.path][m];
    if (op) return { template: t.path, op };
  }
  return { template: matches[0]?.path ?? null, op: null };
}

const Ajv2020 = Ajv2020Module.default ?? Ajv2020Module;
const ajv = new Ajv2020({ strict: false, allErrors: true, validateFormats: false });
const BASE = 'https://flexmbd.invalid/openapi.json';
ajv.addSchema({ ...doc, $id: BASE });
const pointer = (...parts) =>
  '#/' + parts.map((p) => String(p).replace(/~/g, '~0').replace(/\//g, '~1')).join('/');
const validators = new Map();
// A response object, or the one its $ref names (components/responses), with its JSON pointer.
function responseAt(template, method, key) {
  let at = ['paths', template, method, 'responses', key];
  let r = doc.paths[template][method].responses[key];
  while (r && r.$ref) {
    at = r.$ref.replace(/^#\//, '').split('/').map((p) => p.replace(/~1/g, '/').replace(/~0/g, '~'));
    r = at.reduce((o, k) => o?.[k], doc);
  }
  return { response: r, at };
}
function validatorFor(at) {
  const ref = BASE + pointer(...at, 'content', 'application/json', 'schema');
  if (!validators.has(ref)) validators.set(ref, ajv.compile({ $ref: ref }));
  return validators.get(ref);
}

// Pre-routing refusals (a missing token, too many requests in flight) and the catch-all for
// unknown endpoints or methods answer before any route: the document describes them once, in
// info.description, with the Error schema.
const errorSchema = ajv.compile({ $ref: BASE + pointer('components', 'schemas', 'Error') });

function check(line) {
  const { method, path, status } = line;
  const { template, op } = operation(method, path);
  if (!op) {
    if ([401, 404, 429].includes(status) && (line.body === undefined || errorSchema(line.body)))
      return null;
    return `${method} ${path} -> ${status}: no documented operation` +
           (template ? ` (path ${template} has no ${method})` : '');
  }
  const key = op.responses[String(status)] ? String(status) : 'default';
  const { response, at } = responseAt(template, docMethod(method), key);
  if (!response) return `${method} ${template} -> ${status}: status not documented`;
  if (line.body === undefined) return null;  // not JSON (CSV, SVG) or too large to log
  if (!response.content?.['application/json'])
    return `${method} ${template} -> ${status}: JSON body, but no application/json documented`;
  const validate = validatorFor(at);
  if (validate(line.body)) return null;
  return `${method} ${template} -> ${status}: ` + ajv.errorsText(validate.errors) +
         `; body ${JSON.stringify(line.body).slice(0, 300)}`;
}

test('every response the server tests received matches the document', (t) => {
  const dir = process.env.FLEXMBD_API_LOG;
  if (!dir) {
    t.skip('FLEXMBD_API_LOG is not set: scripts/test sets it for the C++ suite and these tests');
    return;
  }
  const logDir = isAbsolute(dir) ? dir : join(root, dir);
  assert.ok(existsSync(logDir), `no response log in ${logDir}: run the C++ suite first`);
  const lines = readdirSync(logDir)
    .filter((f) => f.endsWith('.jsonl'))
    .flatMap((f) => readFileSync(join(logDir, f), 'utf8').split('\n').filter(Boolean))
    .map((l) => JSON.parse(l));
  // The C++ server tests make well over a thousand requests; far fewer means the log is not
  // the suite's (a test that checked nothing would pass).
  assert.ok(lines.length >= 500, `only ${lines.length} logged responses in ${logDir}`);
  const seen = new Set();
  const problems = [];
  for (const line of lines) {
    const { op, template } = operation(line.method, line.path);
    if (op) seen.add(`${docMethod(line.method)} ${template} ${line.status}`);
    const p = check(line);
    if (p && !problems.includes(p)) problems.push(p);
  }
  assert.deepEqual(problems, [], `${problems.length} responses differ from server/openapi.json`);
  // Every documented operation was exercised by some test.
  const untested = [];
  for (const [p, item] of Object.entries(doc.paths))
    for (const m of METHODS)
      if (item[m] && ![...seen].some((s) => s.startsWith(`${m} ${p} `))) untested.push(`${m} ${p}`);
  assert.deepEqual(untested, [], 'documented operations no server test called');
});

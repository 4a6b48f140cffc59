// web/src/status.js: the page accepts every status the server spells (server/jobs.h:
// toString), `interrupted` included (a run whose server stopped before it ended, listed so
// after a restart): it is final (polling stops) and shown as a failure.
// Run: node --test tests/web/status.test.mjs
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { FINAL_STATUSES, isFailure, isFinal } from '../../web/src/status.js';

test('the final statuses are the server\'s, interrupted included', () => {
  // Reference: docs/server.md "Jobs" (done, failed, cancelled, interrupted end a job).
  assert.deepEqual([...FINAL_STATUSES].sort(), ['cancelled', 'done', 'failed', 'interrupted']);
  for (const s of ['queued', 'running']) assert.equal(isFinal(s), false, s);
  for (const s of FINAL_STATUSES) assert.equal(isFinal(s), true, s);
});

test('interrupted and failed are shown as failures, the others not', () => {
  assert.equal(isFailure('interrupted'), true);
  assert.equal(isFailure('failed'), true);
  for (const s of ['queued', 'running', 'done', 'cancelled']) assert.equal(isFailure(s), false, s);
});

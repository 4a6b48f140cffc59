// Job statuses as the server spells them (server/jobs.h, docs/server.md "Jobs"): a run or a
// trade-off is queued, then running, then ends done, failed or cancelled; one whose server
// stopped before it ended is listed after a restart as interrupted.
export const FINAL_STATUSES = Object.freeze(['done', 'failed', 'cancelled', 'interrupted']);

// True once a job has ended: its status will not change again.
export function isFinal(status) { return FINAL_STATUSES.includes(status); }

// True for an end that did not give the whole result (shown as an error).
export function isFailure(status) { return status === 'failed' || status === 'interrupted'; }

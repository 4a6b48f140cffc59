// Job statuses as the server spells them (server/jobs.h, docs/server.md "Jobs"): a run or a
// trade-off is queued, then running, then ends done, failed or cancelled.
export const FINAL_STATUSES = Object.freeze(['done', 'failed', 'cancelled']);

// True once a job has ended: its status will not change again.
export function isFinal(status) { return FINAL_STATUSES.includes(status); }

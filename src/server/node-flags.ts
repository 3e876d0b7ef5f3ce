/**
 * The V8 options the results server runs with. `npm start` (package.json), the systemd unit
 * (deploy/emoface.service, docs/server.md) and the harness that starts servers for the tests and the
 * benchmark (harness.ts) all pass exactly these; tests/server/deploy.test.ts and production.test.ts
 * check that they agree. They must be given on node's command line (or in NODE_OPTIONS): V8 sizes its
 * heap when the process starts, so setting them from inside the server does nothing.
 *
 * `--max-semi-space-size=32` (MiB): a young generation of 2 × 32 MiB instead of V8's default 2 × 16.
 * A trial PUT allocates a few kB that live until its batch commits, and hundreds are in flight at
 * once under load; in the smaller young generation they were scavenged and copied several times each.
 * Measured on the saturation scenario (200 participants back to back on PostgreSQL, npm run bench --
 * server's lean client, three servers each, interleaved, two cores, 2026-12-25): server CPU per PUT
 * median 0.19 → 0.15 ms, throughput median 4,600 → 5,200 PUT/s. The cost is at most 32 MiB more
 * resident memory.
 */
export const SERVER_NODE_FLAGS: readonly string[] = Object.freeze(['--max-semi-space-size=32']);

// Runs every tests/e2e/*.test.mjs one file at a time (each starts its own server, and ray tracing
// wants the CPU to itself), prints the spec report and a closing "N passed, N failed" line, and
// exits non-zero when anything failed or nothing ran.
//
//   npm --prefix web run e2e                                  (builds web/dist first)

import { existsSync, readdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { run } from 'node:test';
import { spec } from 'node:test/reporters';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
if (!existsSync(join(here, '..', '..', 'web', 'dist', 'index.html'))) {
  console.error('web/dist/index.html is missing: run `npm --prefix web run build` first');
  process.exit(1);
}

const only = process.argv.slice(2);
const files = readdirSync(here)
  .filter((name) => name.endsWith('.test.mjs'))
  .filter((name) => only.length === 0 || only.some((pattern) => name.includes(pattern)))
  .sort()
  .map((name) => join(here, name));

let passed = 0;
let failed = 0;
const stream = run({ files, concurrency: 1 });
// Count tests, not the suites that group them.
stream.on('test:pass', (data) => {
  if (data.details?.type !== 'suite') passed++;
});
stream.on('test:fail', (data) => {
  if (data.details?.type !== 'suite') failed++;
});
const report = stream.compose(new spec());
report.pipe(process.stdout, { end: false });
// After the report, so the count is the last line.
report.on('end', () => {
  console.log(`${passed} passed, ${failed} failed`);
  process.exitCode = failed > 0 || passed === 0 ? 1 : 0;
});

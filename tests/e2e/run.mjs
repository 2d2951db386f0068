// Runs every end-to-end test file in order; exit code 1 when any fails.
// Usage: node tests/e2e/run.mjs [name-filter]
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { SHOTS } from './lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const files = ['unit.test.mjs', 'crowd.test.mjs', 'crowd-touch.test.mjs', 'crowd-errors.test.mjs', 'dashboard.test.mjs', 'dashboard-admin.test.mjs', 'wiring.test.mjs', 'live.test.mjs', 'task-live.test.mjs'].filter((f) => !process.argv[2] || f.includes(process.argv[2]));
let failed = 0;
for (const f of files) {
  const t0 = Date.now();
  console.log(`e2e ${f} ...`);
  try {
    const mod = await import(pathToFileURL(path.join(here, f)).href);
    await mod.default();
    console.log(`e2e ${f} ok (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
  } catch (e) {
    failed += 1;
    console.error(`e2e ${f} FAILED: ${e && e.stack ? e.stack : e}`);
  }
}
console.log(`screenshots in ${SHOTS}`);
process.exit(failed ? 1 : 0);

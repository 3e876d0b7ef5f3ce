/**
 * `npm run render:goldens`: re-renders the golden images of the render tests (tests/e2e/goldens/) after an
 * intended visual change (new heads, lighting, renderer). Look at them before committing.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { resolveHeadFile } from '../src/cli/render-batch.js';
import { openRenderSession } from '../src/cli/render.js';
import { GOLDENS, GOLDEN_DIR } from './goldens.js';

const head = resolveHeadFile('male');
const session = await openRenderSession([head]);
mkdirSync(GOLDEN_DIR, { recursive: true });
for (const g of GOLDENS) {
  writeFileSync(join(GOLDEN_DIR, `${g.name}.png`), await session.render(g.job, head));
  process.stderr.write(`${g.name}.png\n`);
}
await session.close();

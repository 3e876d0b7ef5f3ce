/**
 * Test helper for the render command's batch specs: a temporary folder, specs written into it and
 * expanded with a command line (as `npm run -s render -- … --batch spec.json` does), and the paper's
 * protocol written next to them with one field set.
 */
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseRenderArgs } from '../../src/cli/render-args.js';
import { expandBatch } from '../../src/cli/render-batch.js';

const root = new URL('../..', import.meta.url).pathname;

/** A fresh folder under the OS temp dir, and functions that write specs and protocols into it. */
export function batchFixture(prefix: string) {
  const dir = mkdtempSync(join(tmpdir(), `emoface-${prefix}-`));
  let specs = 0;
  let protocols = 0;
  return {
    dir,
    /** Writes `spec` and expands it with `argv` before `--batch spec --out dir/out`. */
    expand(spec: object, argv: string[] = []) {
      const file = join(dir, `spec-${++specs}.json`);
      writeFileSync(file, JSON.stringify(spec));
      const args = parseRenderArgs([...argv, '--batch', file, '--out', join(dir, 'out')]);
      return expandBatch(file, args.job, args.given);
    },
    /**
     * The paper's protocol with `field` set to `value` (removed when undefined), its heads the bundled
     * files; returns the path of the written file.
     */
    protocolFile(field: string, value: string | undefined): string {
      const p = JSON.parse(readFileSync(join(root, 'src/study/protocols/broekens2010.json'), 'utf8'));
      if (value === undefined) delete p[field];
      else p[field] = value;
      p.heads = { male: join(root, 'public/heads/male.glb'), female: join(root, 'public/heads/female.glb') };
      const file = join(dir, `protocol-${++protocols}.json`);
      writeFileSync(file, JSON.stringify(p));
      return file;
    },
  };
}

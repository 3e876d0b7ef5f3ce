import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { defaultJob } from '../../src/cli/render-args.js';
import { expandBatch } from '../../src/cli/render-batch.js';

const dir = mkdtempSync(join(tmpdir(), 'emoface-batch-'));
const spec = (json: unknown, name = 'spec.json') => {
  const file = join(dir, name);
  writeFileSync(file, JSON.stringify(json));
  return file;
};

describe('render batch specs (validated by the generated validateRenderBatch)', () => {
  it('expands a protocol into conditions × expressions named c<condition>-<expression>', () => {
    const jobs = expandBatch(spec({ protocol: 'broekens2010', defaults: { size: 64 } }), defaultJob());
    expect(jobs).toHaveLength(60);
    expect(jobs[0]).toMatchObject({ name: 'c1-joy', job: { size: 64, head: 'male' } });
  });

  it('needs a protocol or stimuli', () => {
    expect(() => expandBatch(spec({ defaults: { size: 64 } }), defaultJob())).toThrow(
      /--batch: .*spec\.json: must have required property 'protocol'/,
    );
  });

  it('names an unknown option in defaults and in a stimulus', () => {
    expect(() =>
      expandBatch(spec({ protocol: 'broekens2010', defaults: { sise: 64 } }), defaultJob()),
    ).toThrow(/spec\.json\/defaults: must NOT have unevaluated properties "sise"/);
    expect(() => expandBatch(spec({ stimuli: [{ name: 'a', colour: 'red' }] }), defaultJob())).toThrow(
      /spec\.json\/stimuli\/0: must NOT have unevaluated properties "colour"/,
    );
  });
});

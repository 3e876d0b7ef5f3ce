/**
 * `deformation` in render batch specs and protocols (src/cli/render-batch.ts): read from defaults,
 * stimuli and a protocol, overridden by the command line or the spec's defaults, and a head without a
 * sculpted companion named before any browser starts.
 */
import { copyFileSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { batchFixture } from './batch-fixture.js';
import { sculptedFile } from '../../src/cli/render-batch.js';
import { sculptedUrl } from '../../src/render/sculpted-format.js';
import { validateProtocol } from '../../src/generated/validators.js';

const { dir, expand, protocolFile: protocolWith } = batchFixture('deformation');
const protocolFile = (v: string | undefined) => protocolWith('deformation', v);
const root = new URL('../..', import.meta.url).pathname;

describe('deformation in batch specs and protocols', () => {
  it('is read from defaults and from each stimulus; regions when absent', () => {
    const jobs = expand({
      defaults: { deformation: 'sculpted' },
      stimuli: [{ name: 'a' }, { name: 'b', deformation: 'regions' }],
    });
    expect(jobs.map((j) => j.job.deformation)).toEqual(['sculpted', 'regions']);
    expect(expand({ stimuli: [{ name: 'c' }] })[0]!.job.deformation).toBe('regions');
  });

  it('a bad value names the field and the allowed values', () => {
    expect(() => expand({ stimuli: [{ name: 'a', deformation: 'clay' }] })).toThrow(
      /stimuli\/0\/deformation: must be equal to one of the allowed values \("regions", "sculpted"\)/,
    );
  });

  it("a protocol's stimuli take its deformation unless the spec or the command line names one", () => {
    const sculpted = protocolFile('sculpted');
    const of = (spec: object, argv: string[] = []) =>
      new Set(expand(spec, argv).map((j) => j.job.deformation));
    expect(of({ protocol: sculpted })).toEqual(new Set(['sculpted']));
    expect(of({ protocol: protocolFile(undefined) })).toEqual(new Set(['regions']));
    expect(of({ protocol: sculpted, defaults: { deformation: 'regions' } })).toEqual(new Set(['regions']));
    expect(of({ protocol: sculpted }, ['--deformation', 'regions'])).toEqual(new Set(['regions']));
  });

  it('the protocol schema allows regions and sculpted only', () => {
    const p = JSON.parse(readFileSync(join(root, 'src/study/protocols/broekens2010.json'), 'utf8'));
    expect(validateProtocol({ ...p, deformation: 'sculpted' })).toBe(true);
    expect(validateProtocol({ ...p, deformation: 'clay' })).toBe(false);
  });

  it('a head without a companion is named, with the file it lacks', () => {
    const mine = join(dir, 'mine.glb');
    copyFileSync(join(root, 'public/heads/male.glb'), mine);
    expect(() => expand({ stimuli: [{ name: 'a', head: mine, deformation: 'sculpted' }] })).toThrow(
      `deformation sculpted: head ${JSON.stringify(mine)} has no sculpted companion ${join(dir, 'mine.sculpted.glb')}`,
    );
    // regions needs none.
    expect(expand({ stimuli: [{ name: 'a', head: mine }] })[0]!.job.deformation).toBe('regions');
  });

  it('the companion sits beside the head: file and URL', () => {
    expect(sculptedFile('/x/heads/male.glb')).toBe('/x/heads/male.sculpted.glb');
    expect(sculptedUrl('heads/female.glb')).toBe('heads/female.sculpted.glb');
    expect(sculptedUrl('https://a.b/heads/male.glb?v=2#x')).toBe('https://a.b/heads/male.sculpted.glb?v=2#x');
    expect(sculptedUrl('/__heads/0123abcd.glb')).toBe('/__heads/0123abcd.sculpted.glb');
  });
});

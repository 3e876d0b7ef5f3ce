/**
 * Reproducibility: rebuilding the heads from the cached wheel gives the committed bytes, and the
 * catalogue public/heads/heads.json describes the committed set.
 *
 * `npm test` rebuilds the two bundled heads and one head of the rest of the set (female-old-asian: a
 * fitted lid opening, an old head's skin and resting wrinkles) — about 5 s of CPU each. Every other
 * committed head is checked against the catalogue's size and sha256; `EMOFACE_HEADS_FULL=1` rebuilds
 * all twelve. Skipped when the wheel is not in .cache/anny (run `npm run heads` once to fetch it).
 */
import { createHash } from 'node:crypto';
import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { validateHeads } from '../src/generated/validators.js';
import type { Heads } from '../src/generated/schema-types.js';
import { buildHead } from '../scripts/heads/head.js';
import { ALIASES, AGES, ANCESTRIES, HEAD_SET, SET_TARGET_FILES, SEXES } from '../scripts/heads/set.js';
import { ENGINE_EXPRESSIONS } from '../scripts/heads/targets.js';
import { WHEEL, loadWheel, readSourceFiles } from '../scripts/heads/source.js';

const cached = existsSync(`.cache/anny/${WHEEL.name}`);
const catalogue = JSON.parse(readFileSync('public/heads/heads.json', 'utf8')) as Heads;
const sha256 = (b: Uint8Array) => createHash('sha256').update(b).digest('hex');
/** The heads `npm test` rebuilds. */
const REBUILT = new Set(
  process.env['EMOFACE_HEADS_FULL'] === '1'
    ? HEAD_SET.map((h) => h.identity!.id)
    : ['male-young-caucasian', 'female-young-caucasian', 'female-old-asian'],
);

describe('public/heads/heads.json', () => {
  it('validates against schemas/heads.schema.json', () => {
    expect(validateHeads(catalogue), JSON.stringify(validateHeads.errors)).toBe(true);
  });

  it('lists female / male × young / old × african / asian / caucasian as <sex>-<age>-<ancestry>', () => {
    const want = SEXES.flatMap((s) => AGES.flatMap((a) => ANCESTRIES.map((c) => `${s}-${a}-${c}`)));
    expect(catalogue.heads.map((h) => h.id)).toEqual(want);
    for (const h of catalogue.heads) {
      expect(h.id).toBe(`${h.sex}-${h.age}-${h.ancestry}`);
      expect(h.macro).toEqual({ [`${h.ancestry}-${h.sex}-${h.age}`]: 1 });
    }
  });

  it('keeps male and female as aliases of today’s two files, the only bundled heads', () => {
    expect(catalogue.aliases).toEqual({ male: 'male-young-caucasian', female: 'female-young-caucasian' });
    expect(catalogue.aliases).toEqual(ALIASES);
    const byId = new Map(catalogue.heads.map((h) => [h.id, h]));
    expect(byId.get('male-young-caucasian')).toMatchObject({
      file: 'male.glb',
      rig: 'male.rig.json',
      bundled: true,
    });
    expect(byId.get('female-young-caucasian')).toMatchObject({
      file: 'female.glb',
      rig: 'female.rig.json',
      bundled: true,
    });
    expect(
      catalogue.heads
        .filter((h) => h.bundled)
        .map((h) => h.id)
        .sort(),
    ).toEqual(['female-young-caucasian', 'male-young-caucasian']);
  });

  it('gives the size and sha256 of every committed head file', () => {
    let checked = 0;
    for (const h of catalogue.heads) {
      const path = `public/heads/${h.file}`;
      if (!h.bundled && !existsSync(path)) continue; // an optional download, not in this checkout
      const bytes = readFileSync(path);
      expect(bytes.length, h.file).toBe(h.bytes);
      expect(sha256(bytes), h.file).toBe(h.sha256);
      expect(existsSync(`public/heads/${h.rig}`), h.rig).toBe(true);
      checked++;
    }
    expect(checked).toBeGreaterThanOrEqual(2);
  });
});

describe.skipIf(!cached)('npm run heads', () => {
  it('rebuilds byte-identical glb and rig JSON files', { timeout: 600_000 }, async () => {
    const files = readSourceFiles(loadWheel('.cache/anny'), SET_TARGET_FILES);
    const byId = new Map(catalogue.heads.map((h) => [h.id, h]));
    for (const spec of HEAD_SET.filter((s) => REBUILT.has(s.identity!.id))) {
      const { glb, rig } = await buildHead(files, spec, ENGINE_EXPRESSIONS);
      const entry = byId.get(spec.identity!.id)!;
      // The catalogue's digest is of this build's bytes (so an optional download can be checked).
      expect(sha256(glb), `${spec.name}.glb differs from heads.json's sha256`).toBe(entry.sha256);
      if (!existsSync(`public/heads/${spec.name}.glb`)) continue;
      const committed = readFileSync(`public/heads/${spec.name}.glb`);
      expect(Buffer.from(glb).equals(committed), `${spec.name}.glb differs from a fresh build`).toBe(true);
      expect(JSON.stringify(rig, null, 2) + '\n').toBe(
        readFileSync(`public/heads/${spec.name}.rig.json`, 'utf8'),
      );
    }
  });
});

/**
 * `npm run -s retarget`: fits the meshopt-compressed fixture to the same map the heads build embedded,
 * prints the fit per expression, embeds a map the renderer reads, and rejects bad input in one line.
 */
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Document, Logger, NodeIO } from '@gltf-transform/core';
import { describe, expect, it } from 'vitest';
import { EXPRESSION_IDS } from '../../src/engine/index.js';

const dir = mkdtempSync(join(tmpdir(), 'emoface-retarget-'));
const run = (...args: string[]) =>
  spawnSync('npx', ['tsx', 'src/cli/retarget.ts', ...args], { encoding: 'utf8', timeout: 120_000 });
const file = 'public/avatars/mh-arkit.meshopt.glb';

describe('npm run retarget', () => {
  it(
    'fits the compressed fixture to the committed map and prints every expression at both gains',
    { timeout: 150_000 },
    () => {
      const hash = createHash('sha256').update(readFileSync(file)).digest('hex').slice(0, 16);
      const cached = `.cache/retarget/${hash}.map.json`;
      if (existsSync(cached)) rmSync(cached);
      const out = join(dir, 'map.json');
      const embed = join(dir, 'embedded.glb');
      const r = run(file, '--out', out, '--embed', embed);
      expect(r.status, r.stderr).toBe(0);
      const committed = JSON.parse(readFileSync('public/avatars/mh-arkit.map.json', 'utf8')) as {
        matrix: number[][];
        anchors: unknown;
      };
      const fitted = JSON.parse(readFileSync(out, 'utf8')) as typeof committed;
      expect(fitted.matrix).toEqual(committed.matrix);
      expect(fitted.anchors).toEqual(committed.anchors);
      for (const id of EXPRESSION_IDS) {
        expect(r.stdout).toMatch(new RegExp(`^${id} +1\\.2 `, 'm'));
        expect(r.stdout).toMatch(new RegExp(`^${id} +2\\.4 `, 'm'));
      }
      expect(r.stdout).toMatch(/^shapes 39, rank 39$/m);
      expect(existsSync(cached)).toBe(true);
      // A second run reuses the cached fit.
      expect(run(file).stderr).toMatch(/fit cached/);
      expect(existsSync(embed)).toBe(true);
    },
  );

  it(
    'names what is missing, in one line, for a file without ARKit shapes and for a missing file',
    { timeout: 150_000 },
    async () => {
      const doc = new Document();
      const buf = doc.createBuffer();
      const prim = doc
        .createPrimitive()
        .setAttribute(
          'POSITION',
          doc.createAccessor().setType('VEC3').setArray(new Float32Array(9)).setBuffer(buf),
        );
      doc.createScene().addChild(doc.createNode('Box').setMesh(doc.createMesh('Box').addPrimitive(prim)));
      const box = join(dir, 'box.glb');
      writeFileSync(box, await new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR)).writeBinary(doc));
      const a = run(box);
      expect(a.status).toBe(2);
      expect(a.stderr.trim().split('\n')).toEqual([
        'emoface retarget: no mesh has ARKit-named morph targets (jawOpen, mouthSmileLeft, … in mesh.extras.targetNames): rig it in the rig editor',
      ]);
      const b = run(join(dir, 'nope.glb'));
      expect(b.status).toBe(2);
      expect(b.stderr.trim()).toMatch(/nope\.glb: no such file; usage: npm run -s retarget/);
    },
  );
});

/**
 * The browser's solve at load (src/render/arkit-solve.ts), run in Node on the loaded three.js scene:
 * the CC0 fixture with its embedded map stripped gets the map `npm run retarget` writes (same anchors,
 * same matrix to its 6 decimals' rounding), the second load of the same bytes comes from the cache,
 * and an edited file is solved again.
 */
import { readFileSync } from 'node:fs';
import { Logger, NodeIO, type Document } from '@gltf-transform/core';
import { describe, expect, it } from 'vitest';
import { FEATURES, FIELD_LENGTH, parseArkitMap } from '../src/engine/index.js';
import { clearArkitMapCache, loadHead } from '../src/render/index.js';

const io = new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR));
const committed = JSON.parse(readFileSync('public/avatars/mh-arkit.map.json', 'utf8')) as {
  anchors: Record<string, { vertex: number }>;
  shapes: string[];
};

/** Node has no image decoding for three's GLTFLoader: the fixture's skin map is left out (not what is tested). */
function dropTextures(doc: Document): void {
  for (const t of doc.getRoot().listTextures()) t.dispose();
}

/** The fixture's bytes with every node's extras (the embedded map) removed; `nudge` edits one byte of a name. */
async function stripped(nudge = false): Promise<ArrayBuffer> {
  const doc = await io.readBinary(new Uint8Array(readFileSync('public/avatars/mh-arkit.glb')));
  for (const n of doc.getRoot().listNodes()) n.setExtras({});
  dropTextures(doc);
  if (nudge) doc.getRoot().getAsset().generator = 'emoface test (edited)';
  const b = await io.writeBinary(doc);
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;
}

describe('an ARKit avatar without an embedded map', () => {
  it(
    'is solved at load to the map npm run retarget writes, then cached by content',
    { timeout: 60_000 },
    async () => {
      await clearArkitMapCache();
      const bytes = await stripped();
      const head = await loadHead(bytes, { name: 'mh-arkit-nomap.glb' });
      const a = head.arkit!;
      expect(a.solved?.from).toBe('solved');
      expect(a.solved!.ms).toBeGreaterThan(0);
      const want = parseArkitMap(committed);
      expect(a.map.shapes).toEqual(want.shapes);
      let worst = 0;
      for (let i = 0; i < want.matrix.length; i++)
        worst = Math.max(worst, Math.abs(a.map.matrix[i]! - want.matrix[i]!));
      // The committed file rounds to 6 decimals; weights per metre are up to ~10³.
      expect(worst).toBeLessThan(1e-5);
      expect(a.anchors).toHaveLength(FEATURES.length);
      expect(a.map.matrix).toHaveLength(want.shapes.length * FIELD_LENGTH);

      const again = await loadHead(bytes.slice(0), { name: 'copy.glb' });
      expect(again.arkit!.solved?.from).toBe('memory');
      expect(Array.from(again.arkit!.map.matrix)).toEqual(Array.from(a.map.matrix));

      const edited = await loadHead(await stripped(true));
      expect(edited.arkit!.solved?.from).toBe('solved');
    },
  );

  it('with its map embedded, uses it and solves nothing', { timeout: 60_000 }, async () => {
    const doc = await io.readBinary(new Uint8Array(readFileSync('public/avatars/mh-arkit.glb')));
    dropTextures(doc);
    const b = await io.writeBinary(doc);
    const head = await loadHead(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer);
    expect(head.arkit!.solved).toBeUndefined();
  });
});

/**
 * The rig library's checks and auto-placement on a full-body avatar (the CC0 fixture): a 1.67 m body is
 * recognised as metres, centimetres are caught, the orientation check looks at the head, and
 * auto-placement finds the face on the body.
 */
import { readFileSync } from 'node:fs';
import { Logger, NodeIO } from '@gltf-transform/core';
import { describe, expect, it } from 'vitest';
import { FEATURES } from '../../src/engine/index.js';
import { autoPlace, eyeCentres } from '../../src/rig/autoplace.js';
import { bodyScale, headOfBody } from '../../src/rig/body.js';
import { checkOrientation, checkScale } from '../../src/rig/checks.js';
import { weldPrimitives } from '../../src/rig/mesh.js';

async function body() {
  const doc = await new NodeIO()
    .setLogger(new Logger(Logger.Verbosity.ERROR))
    .readBinary(new Uint8Array(readFileSync('public/avatars/mh-arkit.glb')));
  const prims = doc
    .getRoot()
    .listMeshes()
    .filter((m) => m.getName() === 'HeadMesh' || m.getName() === 'BodyMesh')
    .map((m) => {
      const p = m.listPrimitives()[0]!;
      return { positions: p.getAttribute('POSITION')!.getArray()!, indices: p.getIndices()!.getArray()! };
    });
  return weldPrimitives(prims);
}

describe('a full-body avatar in the rig library', () => {
  it('is recognised as metres by its height, and centimetres are caught', async () => {
    const mesh = await body();
    const sc = checkScale(mesh.positions);
    expect(sc.ok).toBe(true);
    expect(sc.rescale).toBe(1);
    expect(sc.message).toMatch(/^a full body 1\.67 m tall: in metres/);
    const cm = checkScale(mesh.positions.map((x) => x * 100));
    expect(cm.ok).toBe(false);
    expect(cm.rescale).toBe(0.01);
    expect(bodyScale(mesh.positions.map((x) => x * 1000))?.scale).toBe(0.001);
    // A head is not a body.
    expect(bodyScale(headOfBody(mesh.positions, mesh.indices).positions)).toBeNull();
  });

  it('checks the orientation on the head and auto-places the anchors on the face', async () => {
    const mesh = await body();
    const head = headOfBody(mesh.positions, mesh.indices);
    expect(checkOrientation(head.positions).ok).toBe(true);
    // The eyes as the editor finds them: the file's eyeball primitives (no emoface pivots in this file).
    const { readHead } = await import('../../src/rig/gltf.js');
    const doc = await new NodeIO()
      .setLogger(new Logger(Logger.Verbosity.ERROR))
      .readBinary(new Uint8Array(readFileSync('public/avatars/mh-arkit.glb')));
    const eyes = eyeCentres(readHead(doc));
    expect(eyes).not.toBeNull();
    const placed = autoPlace(weldPrimitives([head]), { eyes }).anchors;
    // Against the anchors located from the avatar's ARKit shapes (within 7 mm of the bundled heads').
    const located = (
      JSON.parse(readFileSync('public/avatars/mh-arkit.map.json', 'utf8')) as {
        anchors: Record<string, { position: number[] }>;
      }
    ).anchors;
    const dist = Object.fromEntries(
      FEATURES.map((f) => {
        const p = placed[f],
          q = located[f]!.position;
        return [f, Math.hypot(p[0] - q[0]!, p[1] - q[1]!, p[2] - q[2]!)];
      }),
    );
    // Every anchor within 7.5 mm (measured 2026-12-22: outer brows 6.8, inner brows 5.9, chin 5.8, lower
    // lips 4.9, upper lids 4.0, the rest ≤ 2.8 mm; before the eyes were used, the template-scaled upper
    // face was 12–24 mm off).
    if (process.env['EMOFACE_ANCHOR_TABLE']) console.log(dist);
    for (const f of FEATURES) expect(dist[f], f).toBeLessThan(0.0075);
  });
});

describe('the editor shows an avatar with its own textures', () => {
  it('passes each textured primitive its uvs and base colour image (png, jpeg, webp, ktx2; not others)', async () => {
    const { PNG } = await import('pngjs');
    const { readHead } = await import('../../src/rig/gltf.js');
    const { baseTextures } = await import('../../src/rig-editor/skin-input.js');
    const doc = await new NodeIO()
      .setLogger(new Logger(Logger.Verbosity.ERROR))
      .readBinary(new Uint8Array(readFileSync('public/avatars/mh-arkit.glb')));
    // Give the head a planar uv map and a checker texture of its own (the fixture's skin map is a JPEG).
    const png = new PNG({ width: 8, height: 8 });
    for (let i = 0; i < 64; i++)
      png.data.set((i + (i >> 3)) % 2 ? [200, 40, 40, 255] : [40, 40, 200, 255], 4 * i);
    const image = PNG.sync.write(png);
    const head = doc
      .getRoot()
      .listMeshes()
      .find((m) => m.getName() === 'HeadMesh')!
      .listPrimitives()[0]!;
    const pos = head.getAttribute('POSITION')!;
    const uv = new Float32Array(2 * pos.getCount());
    for (let v = 0; v < pos.getCount(); v++) {
      const [x, y] = pos.getElement(v, []) as number[];
      uv.set([x! * 5, y! * 5], 2 * v);
    }
    head.setAttribute('TEXCOORD_0', doc.createAccessor().setType('VEC2').setArray(uv));
    const tex = doc.createTexture('skin').setImage(new Uint8Array(image)).setMimeType('image/png');
    head.getMaterial()!.setBaseColorTexture(tex);
    const other = doc.createTexture('avif').setImage(new Uint8Array(64)).setMimeType('image/avif');
    const teeth = doc
      .getRoot()
      .listMeshes()
      .find((m) => m.getName() === 'Teeth')!
      .listPrimitives()[0]!;
    teeth.setAttribute(
      'TEXCOORD_0',
      doc
        .createAccessor()
        .setType('VEC2')
        .setArray(new Float32Array(2 * teeth.getAttribute('POSITION')!.getCount())),
    );
    teeth.getMaterial()!.setBaseColorTexture(other);

    const source = readHead(doc);
    const all = [...source.primitives, ...source.eyes.left, ...source.eyes.right];
    const textures = baseTextures(all);
    expect(textures).toHaveLength(all.length);
    const i = all.findIndex((p) => p.primitive === head);
    expect(textures[i]).toMatchObject({ mimeType: 'image/png' });
    expect(Array.from(textures[i]!.uvs)).toEqual(Array.from(uv));
    expect(Buffer.from(textures[i]!.bytes).equals(image)).toBe(true);
    // An image neither the browser nor the Basis transcoder decodes: left plain; so are untextured ones.
    const t = all.findIndex((p) => p.primitive === teeth);
    expect(textures[t]).toBeNull();
    // KTX2 goes to the view (which transcodes it, src/render/decoders.ts decodeKtx2).
    other.setMimeType('image/ktx2');
    expect(baseTextures(all)[t]).toMatchObject({ mimeType: 'image/ktx2' });
    other.setMimeType('image/avif');
    // Every other primitive with a PNG/JPEG/WebP base colour texture (the fixture's skin map) gets it.
    const textured = all.filter((p) => {
      const t = p.primitive.getMaterial()?.getBaseColorTexture();
      return !!t && t.getMimeType() !== 'image/avif' && !!p.primitive.getAttribute('TEXCOORD_0');
    });
    expect(textured.length).toBeGreaterThan(1);
    expect(textures.filter((t) => t !== null)).toHaveLength(textured.length);
  });
});

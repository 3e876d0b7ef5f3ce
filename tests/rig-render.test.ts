/**
 * src/render against the committed heads, in Node (no WebGL needed): binding, errors, and the
 * feature → influence mapping of applyFeatureDisplacements and applyIdle.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { FEATURES, createField, expressionVectors, toRendererFrame } from '../src/engine/index.js';
import {
  HeadFormatError,
  REQUIRED_TARGETS,
  applyExpressionWeights,
  applyFeatureDisplacements,
  applyIdle,
  loadHead,
} from '../src/render/index.js';

function bytes(name: string): ArrayBuffer {
  const b = readFileSync(`public/heads/${name}.glb`);
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
}

describe.each(['male', 'female'])('loadHead(%s)', (name) => {
  it('binds every required target once, shared by all Face primitives', async () => {
    const head = await loadHead(bytes(name));
    expect(head.faceMeshes).toHaveLength(4);
    for (const m of head.faceMeshes) expect(m.morphTargetInfluences).toBe(head.influences);
    for (const t of REQUIRED_TARGETS) expect(head.targetNames).toContain(t);
    expect(head.basisIndex).toHaveLength(54);
    expect(head.eyes.left.position.x).toBeGreaterThan(0.02);
    expect(head.pivots.neck.z).toBeLessThan(0);
  });

  it('writes Table 1 vectors as renderer-frame basis influences (toRendererFrame)', async () => {
    const head = await loadHead(bytes(name));
    const v = expressionVectors('surprised', 2.4);
    const field = createField();
    FEATURES.forEach((f, i) => field.set(v[f], 3 * i));
    applyFeatureDisplacements(head, field);
    FEATURES.forEach((f, i) => {
      const r = toRendererFrame(v[f]);
      for (let a = 0; a < 3; a++) expect(head.influences[head.basisIndex[3 * i + a]!]).toBeCloseTo(r[a]!, 12);
    });
    // Jaw drops: Table 1 y = +0.01 (down) × 2.4 → renderer y influence −0.024.
    expect(head.influences[head.targetNames.indexOf('Jaw.y')]).toBeCloseTo(-0.024, 12);
  });

  it('applies blink, gaze and head pose', async () => {
    const head = await loadHead(bytes(name));
    applyIdle(head, {
      blink: 1.5,
      eyeYaw: 0.2,
      eyePitch: -0.1,
      headYaw: 0.3,
      headPitch: 0.05,
      headRoll: -0.02,
    });
    expect(head.influences[head.blinkIndex.left]).toBe(1);
    expect(head.influences[head.blinkIndex.right]).toBe(1);
    expect(head.eyes.right.rotation.y).toBeCloseTo(0.2);
    expect(head.eyes.left.rotation.x).toBeCloseTo(-0.1);
    expect(head.root.rotation.y).toBeCloseTo(0.3);
    expect(head.root.position.distanceTo(head.pivots.neck)).toBe(0);
  });

  it('turns the head about the neck pivot: the pivot stays, the eyes swing towards +x for yaw > 0', async () => {
    const head = await loadHead(bytes(name));
    const eye0 = head.pivots.neck.clone(); // any Vector3 (tests do not import three)
    head.root.updateMatrixWorld(true);
    head.eyes.left.getWorldPosition(eye0);
    applyIdle(head, { blink: 0, eyeYaw: 0, eyePitch: 0, headYaw: 0.5, headPitch: 0, headRoll: 0 });
    head.root.updateMatrixWorld(true);
    const eye1 = head.eyes.left.getWorldPosition(head.pivots.neck.clone());
    const pivot = head.pivots.neck.clone();
    // Distance to the pivot is preserved (a rotation about it), and the eye moved to +x.
    expect(eye1.distanceTo(pivot)).toBeCloseTo(eye0.distanceTo(pivot), 9);
    expect(eye1.x - eye0.x).toBeGreaterThan(0.02);
    // At rest the head frame is the file's frame: the left eye sits at its pivot.
    expect(eye0.distanceTo(head.pivots.eyeLeft)).toBeLessThan(1e-6); // pivots are stored to 1 µm
  });

  it('sets baked expression weights and rejects unknown ids', async () => {
    const head = await loadHead(bytes(name));
    applyExpressionWeights(head, { joy: 2.4 });
    expect(head.influences[head.expressionIndex.get('joy')!]).toBe(2.4);
    expect(() => applyExpressionWeights(head, { glee: 1 })).toThrow(/unknown expression "glee"/);
  });
});

describe('loadHead errors', () => {
  it('names a malformed file', async () => {
    await expect(loadHead(new Uint8Array([1, 2, 3, 4]).buffer)).rejects.toThrow(HeadFormatError);
  });

  it('names the missing targets', async () => {
    // Rename one target in the JSON chunk (same length, so the glb stays well-formed).
    const b = new Uint8Array(bytes('male'));
    // (a byte offset: decoding the whole file as text would shift it wherever the header's bytes are not UTF-8)
    const at = Buffer.from(b.buffer).indexOf('"Blink.Right"');
    expect(at).toBeGreaterThan(0);
    b.set(new TextEncoder().encode('"Blink.Rigxx"'), at);
    await expect(loadHead(b.buffer)).rejects.toThrow(/lacks morph target\(s\): Blink\.Right/);
  });
});

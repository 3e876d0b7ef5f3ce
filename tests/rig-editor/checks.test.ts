import { readFileSync } from 'node:fs';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { describe, expect, it } from 'vitest';
import { compose, rotation, scaling } from '../../src/rig/affine.js';
import { checkOrientation, checkScale } from '../../src/rig/checks.js';
import { readHead } from '../../src/rig/gltf.js';

const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
const doc = await io.readBinary(new Uint8Array(readFileSync('public/heads/male.glb')));
const positions = (t = scaling(1)) => {
  const s = readHead(doc, t);
  return Float32Array.from(s.primitives.flatMap((p) => [...p.positions]));
};

describe('scale check', () => {
  it('accepts the bundled head (metres) and offers ×0.01 for one in centimetres', () => {
    expect(checkScale(positions()).ok).toBe(true);
    const cm = checkScale(positions(scaling(100)));
    expect(cm.ok).toBe(false);
    expect(cm.message).toMatch(/centimetres/);
    expect(cm.rescale * cm.height).toBeCloseTo(0.25, 9);
  });
});

describe('orientation check', () => {
  it('accepts the standard orientation and flags a head lying down or turned away', () => {
    expect(checkOrientation(positions()).ok).toBe(true);
    expect(checkOrientation(positions(rotation('x', -90))).ok).toBe(false); // face up
    expect(checkOrientation(positions(rotation('y', 90))).ok).toBe(false); // face along +x
    expect(checkOrientation(positions(rotation('y', 180))).ok).toBe(false); // face along −z
    // The editor's fix: the inverse rotation brings it back.
    expect(checkOrientation(positions(compose(rotation('x', 90), rotation('x', -90)))).ok).toBe(true);
  });
});

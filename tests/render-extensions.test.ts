/**
 * What `loadHead` reads before parsing a file (src/render/head.ts `gltfExtensionsUsed`): the glTF
 * extensions a file uses, from its JSON alone, so the KTX2 transcoder and three-vrm are loaded only for
 * the files that need them.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { gltfExtensionsUsed } from '../src/render/head.js';

const bytes = (path: string) => {
  const b = readFileSync(path);
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
};

describe('gltfExtensionsUsed', () => {
  it('reads the fixture files’ extensions from the glb JSON chunk', () => {
    expect(gltfExtensionsUsed(bytes('public/avatars/mh-arkit.glb'))).toEqual([]);
    expect(gltfExtensionsUsed(bytes('public/avatars/mh-arkit.meshopt.glb')).sort()).toEqual([
      'EXT_meshopt_compression',
      'EXT_texture_webp',
    ]);
    expect(gltfExtensionsUsed(bytes('public/avatars/mh-arkit.ktx2.glb')).sort()).toEqual([
      'EXT_meshopt_compression',
      'KHR_texture_basisu',
    ]);
    expect(gltfExtensionsUsed(bytes('public/avatars/mh-arkit.vrm'))).toContain('VRMC_vrm');
    expect(gltfExtensionsUsed(bytes('public/avatars/mh-arkit-vrm0.vrm'))).toContain('VRM');
    expect(gltfExtensionsUsed(bytes('public/heads/male.glb'))).toEqual(['KHR_mesh_quantization']);
  });

  it('reads .gltf JSON, and answers none for bytes that are neither', () => {
    const json = new TextEncoder().encode(
      JSON.stringify({ asset: { version: '2.0' }, extensionsUsed: ['VRM'] }),
    );
    expect(gltfExtensionsUsed(json.buffer)).toEqual(['VRM']);
    expect(gltfExtensionsUsed(new Uint8Array([1, 2, 3, 4]).buffer)).toEqual([]);
    // A glb whose JSON chunk runs past the end of the file.
    const bad = new Uint8Array(bytes('public/avatars/mh-arkit.vrm').slice(0, 100));
    expect(gltfExtensionsUsed(bad.buffer)).toEqual([]);
  });
});

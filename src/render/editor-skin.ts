/**
 * The rig editor's preview of a head from the heads build with its skin detail and expression wrinkles:
 * the skin textures decoded from the bytes the editor's glTF document holds, on the editor's mesh.
 */
import { BufferAttribute, Texture, type Mesh } from 'three';
import { skinShadingOn, type SkinShading } from './skin.js';

/** One encoded image. */
export interface EncodedImage {
  readonly bytes: Uint8Array;
  readonly mimeType: string;
}

/** What the editor passes for a skin primitive: its uvs, the three images and `extras.emoface.skin`. */
export interface EditorSkinInput {
  /** Two per vertex (TEXCOORD_0). */
  readonly uvs: Float32Array;
  readonly images: {
    readonly detail: EncodedImage;
    readonly pores: EncodedImage;
    readonly wrinkles: EncodedImage;
  };
  readonly extras: unknown;
}

async function decode(image: EncodedImage): Promise<Texture> {
  const blob = new Blob([image.bytes.slice()], { type: image.mimeType });
  const bitmap = await createImageBitmap(blob, {
    imageOrientation: 'none',
    premultiplyAlpha: 'none',
    colorSpaceConversion: 'none',
  });
  return new Texture(bitmap);
}

/** Decodes the images and puts the detailed skin on `mesh` (adding its uvs). */
export async function editorSkin(mesh: Mesh, input: EditorSkinInput): Promise<SkinShading> {
  const [detail, pores, wrinkles] = await Promise.all([
    decode(input.images.detail),
    decode(input.images.pores),
    decode(input.images.wrinkles),
  ]);
  mesh.geometry.setAttribute('uv', new BufferAttribute(input.uvs, 2));
  return skinShadingOn(mesh, { detail, pores, wrinkles }, input.extras);
}

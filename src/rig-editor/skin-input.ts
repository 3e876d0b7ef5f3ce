/**
 * The skin detail of a head from the heads build, as the editor view takes it (src/render/editor-skin.ts):
 * per rigged primitive, its uvs, the skin images and `extras.emoface.skin`, or null. Pure (no DOM).
 */
import type { EditorSkinInput } from '../render/editor-skin.js';
import type { EditorTextureInput } from '../render/editor.js';
import type { HeadSource, SourcePrimitive } from '../rig/gltf.js';

/** One input per rigged primitive of `source`: only the "Skin" primitive of a built head gets one. */
export function skinInputs(source: HeadSource): (EditorSkinInput | null)[] {
  const root = source.doc.getRoot();
  const extras = (
    root
      .listNodes()
      .find((n) => n.getName() === 'Head')
      ?.getExtras() as { emoface?: { skin?: { textures?: Record<string, string> } } } | undefined
  )?.emoface?.skin;
  const image = (name: string | undefined) => {
    const t = root.listTextures().find((x) => x.getName() === name);
    const bytes = t?.getImage();
    return t && bytes ? { bytes, mimeType: t.getMimeType() } : null;
  };
  return source.primitives.map((p) => {
    const uv = p.primitive.getAttribute('TEXCOORD_0');
    if (!extras?.textures || !uv || p.primitive.getMaterial()?.getName() !== 'Skin') return null;
    const detail = image(extras.textures['detail']),
      pores = image(extras.textures['pores']),
      wrinkles = image(extras.textures['wrinkles']);
    if (!detail || !pores || !wrinkles) return null;
    const uvs = new Float32Array(2 * uv.getCount());
    const e = [0, 0];
    for (let v = 0; v < uv.getCount(); v++) uvs.set(uv.getElement(v, e), 2 * v);
    return { uvs, images: { detail, pores, wrinkles }, extras };
  });
}

/** Anchor displacements in the renderer frame (x, y, z per feature) → a Table 1 field `[z, x, −y]`. */
export function tableField(disp: ArrayLike<number>, out = new Float64Array(54)): Float64Array {
  for (let f = 0; f < 18; f++) {
    out[3 * f] = disp[3 * f + 2] ?? 0;
    out[3 * f + 1] = disp[3 * f] ?? 0;
    out[3 * f + 2] = -(disp[3 * f + 1] ?? 0);
  }
  return out;
}

/**
 * The avatar's own base colour textures, one input per primitive (null where a primitive has none, or
 * no TEXCOORD_0, or an image that is none of PNG, JPEG, WebP and KTX2).
 */
export function baseTextures(primitives: readonly SourcePrimitive[]): (EditorTextureInput | null)[] {
  return primitives.map((p) => {
    const tex = p.primitive.getMaterial()?.getBaseColorTexture();
    const uv = p.primitive.getAttribute('TEXCOORD_0');
    const bytes = tex?.getImage();
    const mimeType = tex?.getMimeType() ?? '';
    if (!tex || !uv || !bytes || !/^image\/(png|jpeg|webp|ktx2)$/.test(mimeType)) return null;
    const uvs = new Float32Array(2 * uv.getCount());
    const e = [0, 0];
    for (let v = 0; v < uv.getCount(); v++) uvs.set(uv.getElement(v, e), 2 * v);
    return { uvs, bytes, mimeType };
  });
}

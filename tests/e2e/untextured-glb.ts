/** The CC0 avatar fixture without its skin map: what a texture that did not decode would show. */
import { Logger, NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';

const root = new URL('../..', import.meta.url).pathname;

/** The .glb bytes of `public/avatars/mh-arkit.glb` with every material's base colour texture taken off. */
export async function untexturedAvatarGlb(): Promise<Buffer> {
  const io = new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR)).registerExtensions(ALL_EXTENSIONS);
  const doc = await io.read(`${root}public/avatars/mh-arkit.glb`);
  for (const m of doc.getRoot().listMaterials()) m.setBaseColorTexture(null);
  for (const t of doc.getRoot().listTextures()) t.dispose();
  return Buffer.from(await io.writeBinary(doc));
}

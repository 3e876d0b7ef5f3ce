/**
 * A copy of a head glb whose expression wrinkle maps are flat (every texel 128: no height), for tests
 * that compare a head with and without its wrinkles (same geometry, same other textures).
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { PNG } from 'pngjs';

/** Writes `out`: the glb at `src` with the images named in extras.emoface.skin's wrinkle maps made flat. */
export function writeFlatWrinkleHead(src: string, out: string): void {
  const glb = readFileSync(src);
  const jsonLength = glb.readUInt32LE(12);
  const json = JSON.parse(glb.subarray(20, 20 + jsonLength).toString('utf8')) as {
    images: { name?: string; bufferView: number; mimeType: string }[];
    bufferViews: { buffer: number; byteOffset?: number; byteLength: number }[];
    buffers: { byteLength: number }[];
  };
  const binStart = 20 + jsonLength;
  const binLength = glb.readUInt32LE(binStart);
  let bin = glb.subarray(binStart + 8, binStart + 8 + binLength);
  for (const image of json.images) {
    if (!image.name?.startsWith('Wrinkles')) continue;
    // Uniform, so its size does not matter; PNG whatever the head's map is encoded as (WebP today).
    const flat = new PNG({ width: 64, height: 64 });
    flat.data.fill(128);
    const bytes = PNG.sync.write(flat, { colorType: 6 });
    const pad = (4 - (bin.length % 4)) % 4;
    const offset = bin.length + pad;
    bin = Buffer.concat([bin, Buffer.alloc(pad), bytes]);
    json.bufferViews.push({ buffer: 0, byteOffset: offset, byteLength: bytes.length });
    image.bufferView = json.bufferViews.length - 1;
    image.mimeType = 'image/png';
  }
  const binPad = Buffer.alloc((4 - (bin.length % 4)) % 4);
  bin = Buffer.concat([bin, binPad]);
  json.buffers[0]!.byteLength = bin.length;
  let text = JSON.stringify(json);
  while (text.length % 4 !== 0) text += ' ';
  const jsonBytes = Buffer.from(text, 'utf8');
  const header = Buffer.alloc(12);
  header.writeUInt32LE(0x46546c67, 0);
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + jsonBytes.length + 8 + bin.length, 8);
  const chunk = (len: number, type: number) => {
    const b = Buffer.alloc(8);
    b.writeUInt32LE(len, 0);
    b.writeUInt32LE(type, 4);
    return b;
  };
  writeFileSync(
    out,
    Buffer.concat([
      header,
      chunk(jsonBytes.length, 0x4e4f534a),
      jsonBytes,
      chunk(bin.length, 0x004e4942),
      bin,
    ]),
  );
}

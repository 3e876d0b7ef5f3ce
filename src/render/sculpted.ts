/**
 * `deformation: sculpted` for a bundled head: its sculpted companion (`<name>.sculpted.glb`, built by
 * `npm run heads`, scripts/heads/sculpted.ts) adds MakeHuman's sculpted ARKit face units to the Face
 * mesh as extra morph targets, and its fitted map turns the feature field into their weights
 * (`applyArkitMap`, as for ARKit avatars) instead of into the falloff regions' basis targets. Blink,
 * gaze, head motion and the skin's wrinkles stay the head's own. The companion is fetched only when
 * asked for, so the default path (`regions`) costs nothing.
 */
import type { BufferAttribute, InterleavedBufferAttribute, Mesh, Object3D } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { parseArkitMap, type ArkitMap } from './arkit.js';
import { withDecoders } from './decoders.js';
import { HeadFormatError, type HeadRig } from './head.js';
import { SCULPTED_FORMAT, SCULPTED_MESH, SCULPTED_PREFIX } from './sculpted-format.js';

/** The sculpted path of a head (`HeadRig.sculpted`). */
export interface SculptedBinding {
  /** The fitted map: feature field → weights of the sculpted shapes. */
  readonly map: ArkitMap;
  /** Influence index of each map shape on the Face mesh. */
  readonly index: Int32Array;
  /** Scratch: the map's weights this frame. */
  readonly weights: Float64Array;
}

type Attr = BufferAttribute | InterleavedBufferAttribute;

/** Largest position difference (m) between a companion primitive and the head's: same build or not. */
const SAME_HEAD = 1e-4;

/**
 * Adds the companion's sculpted shapes to a bundled head and returns the head with its
 * {@link SculptedBinding}.
 * @param source the companion's URL or bytes
 * @throws {HeadFormatError} naming the companion and what does not fit
 */
export async function attachSculpted(head: HeadRig, source: string | ArrayBuffer): Promise<HeadRig> {
  const where = typeof source === 'string' ? source : `${source.byteLength}-byte buffer`;
  if (head.arkit)
    throw new HeadFormatError(
      'deformation "sculpted" is for rigged heads; an ARKit avatar always deforms through its own sculpted shapes',
    );
  if (head.sculpted) return head;
  const loader = withDecoders(new GLTFLoader());
  let scene: Object3D;
  try {
    scene = (
      typeof source === 'string' ? await loader.loadAsync(source) : await loader.parseAsync(source, '')
    ).scene;
  } catch (e) {
    throw new HeadFormatError(
      `cannot read the sculpted companion ${where}: ${e instanceof Error ? e.message : String(e)}; only heads built by npm run heads have one (deformation "regions" needs none)`,
    );
  }
  const node = scene.getObjectByName(SCULPTED_MESH);
  const extras = (node?.userData as { emoface?: { format?: unknown; arkitMap?: unknown } } | undefined)
    ?.emoface;
  if (!node || extras?.format !== SCULPTED_FORMAT)
    throw new HeadFormatError(
      `${where} is not a sculpted companion (no node "${SCULPTED_MESH}" with extras.emoface.format "${SCULPTED_FORMAT}")`,
    );
  let map: ArkitMap;
  try {
    map = parseArkitMap(extras.arkitMap);
  } catch (e) {
    throw new HeadFormatError(`${where}: ${e instanceof Error ? e.message : String(e)}`);
  }
  const parts: Mesh[] = [];
  node.traverse((o) => {
    if ((o as Mesh).isMesh) parts.push(o as Mesh);
  });
  if (parts.length !== head.faceMeshes.length)
    throw new HeadFormatError(
      `${where} has ${parts.length} primitives, the head's Face has ${head.faceMeshes.length}: rebuild both with npm run heads`,
    );
  // Check everything before changing the head.
  parts.forEach((p, i) => {
    const f = head.faceMeshes[i]!;
    const a = p.geometry.getAttribute('position') as Attr,
      b = f.geometry.getAttribute('position') as Attr;
    let d = a.count === b.count ? 0 : Infinity;
    for (let v = 0; v < a.count && d <= SAME_HEAD; v++)
      d = Math.max(
        d,
        Math.abs(a.getX(v) - b.getX(v)),
        Math.abs(a.getY(v) - b.getY(v)),
        Math.abs(a.getZ(v) - b.getZ(v)),
      );
    if (d > SAME_HEAD)
      throw new HeadFormatError(
        `${where}: primitive ${i} (${f.name || 'Face'}) does not match the head's vertices: companion and head are from different builds; rebuild both with npm run heads`,
      );
    const names = Object.keys(p.morphTargetDictionary ?? {});
    if (
      map.shapes.some((s) => p.morphTargetDictionary?.[`${SCULPTED_PREFIX}${s}`] === undefined) ||
      names.length !== map.shapes.length
    )
      throw new HeadFormatError(
        `${where}: primitive ${i} does not carry one target per map shape (${map.shapes.length})`,
      );
    if (f.geometry.morphAttributes['normal'] && !p.geometry.morphAttributes['normal'])
      throw new HeadFormatError(
        `${where}: primitive ${i} has no NORMAL deltas (the head's targets have them)`,
      );
  });

  const base = head.influences.length;
  parts.forEach((p, i) => {
    const g = head.faceMeshes[i]!.geometry;
    const dict = head.faceMeshes[i]!.morphTargetDictionary!;
    const src = p.geometry.morphAttributes;
    map.shapes.forEach((s, k) => {
      const j = p.morphTargetDictionary![`${SCULPTED_PREFIX}${s}`]!;
      g.morphAttributes['position']!.push(src['position']![j]!);
      if (g.morphAttributes['normal']) g.morphAttributes['normal'].push(src['normal']![j]!);
      dict[`${SCULPTED_PREFIX}${s}`] = base + k;
    });
  });
  for (let k = 0; k < map.shapes.length; k++) head.influences.push(0);
  const sculpted: SculptedBinding = {
    map,
    index: Int32Array.from(map.shapes, (_, k) => base + k),
    weights: new Float64Array(map.shapes.length),
  };
  return {
    ...head,
    sculpted,
    targetNames: [...head.targetNames, ...map.shapes.map((s) => `${SCULPTED_PREFIX}${s}`)],
  };
}

/**
 * Loading a head glb into a {@link HeadRig}: morph target names are resolved once, here.
 */
import { Group, LoaderUtils, Mesh, Object3D, Vector3 } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { VRM } from '@pixiv/three-vrm';
import { withDecoders, withKtx2 } from './decoders.js';
import {
  bindArkitHead,
  embeddedArkitMap,
  sceneArkitShapes,
  type ArkitBinding,
  type AvatarBones,
} from './arkit-head.js';
import { arkitMapAtLoad } from './arkit-solve.js';
import { attachSculpted, type SculptedBinding } from './sculpted.js';
import { isDeformation, sculptedUrl, type Deformation } from './sculpted-format.js';
import { loadSkinShading, type SkinShading } from './skin.js';
import { BASIS_TARGETS, BLINK_TARGETS, EXPRESSION_TARGETS, NODE_NAMES, REQUIRED_TARGETS } from './names.js';

/** Pivots stored in the glb (`Head` node extras), metres, head frame. */
export interface HeadPivots {
  /** Head rotation pivot at the top of the neck. */
  readonly neck: Vector3;
  readonly eyeLeft: Vector3;
  readonly eyeRight: Vector3;
}

/**
 * A loaded, bound head. Add {@link HeadRig.root} to a scene; drive it with
 * `applyFeatureDisplacements`, `applyExpressionWeights` and `applyIdle`.
 */
export interface HeadRig {
  /** Group to add to the scene; rotating it turns the head about the neck pivot. Positioned at the neck pivot. */
  readonly root: Group;
  /** Every primitive of the `Face` mesh (skin, hair, mouth…); they share one influence array. */
  readonly faceMeshes: readonly Mesh[];
  /** The influence array shared by all face primitives (index = target index). */
  readonly influences: number[];
  /** Target index of each basis target, `3 * featureIndex + axis` (axis 0 x, 1 y, 2 z). */
  readonly basisIndex: Int32Array;
  /** Target index per expression id. */
  readonly expressionIndex: ReadonlyMap<string, number>;
  /** Target indices of Blink.Left and Blink.Right. */
  readonly blinkIndex: { readonly left: number; readonly right: number };
  /** Eyeball nodes; their origin is the eyeball centre, rotating them is gaze. */
  readonly eyes: { readonly left: Object3D; readonly right: Object3D };
  readonly pivots: HeadPivots;
  /** All target names in file order. */
  readonly targetNames: readonly string[];
  /** The skin's detail and expression wrinkles (absent for heads without skin textures); see skin.ts. */
  readonly skin?: SkinShading;
  /** Present for ARKit avatars (arkit-head.ts): the fitted map and the bones it turns; the basis indices are then unused. */
  readonly arkit?: ArkitBinding;
  /**
   * Present when the head was loaded with `deformation: 'sculpted'` (sculpted.ts): the feature field
   * drives the sculpted face units through this map; the basis targets are then unused.
   */
  readonly sculpted?: SculptedBinding;
}

/** Options of {@link loadHead}. */
export interface LoadHeadOptions {
  /**
   * For an ARKit avatar: its fitted map (the JSON `npm run retarget` writes). Default: the one in the
   * file, else one solved at load and cached by the file's content (arkit-solve.ts).
   */
  readonly arkitMap?: unknown;
  /** Name of a file given as bytes, for the solved map's `source.file` and error messages. */
  readonly name?: string;
  /**
   * How a rigged head realises the feature field: `regions` (its falloff regions, the default) or
   * `sculpted` (MakeHuman's sculpted ARKit face units, from the head's companion file
   * `<name>.sculpted.glb`, fetched only then; see docs/avatars.md). An ARKit avatar always deforms
   * through its own shapes and ignores this.
   */
  readonly deformation?: Deformation;
  /** With `deformation: 'sculpted'`: the companion's URL or bytes. Default: the head's URL with `.sculpted.glb`. */
  readonly sculpted?: string | ArrayBuffer;
}

/** Thrown when a head file is malformed or lacks a required target. */
export class HeadFormatError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'HeadFormatError';
  }
}

function vec(value: unknown, what: string): Vector3 {
  if (
    !Array.isArray(value) ||
    value.length !== 3 ||
    !value.every((x) => typeof x === 'number' && Number.isFinite(x))
  ) {
    throw new HeadFormatError(`head file: ${what} must be [x, y, z] in metres, got ${JSON.stringify(value)}`);
  }
  return new Vector3(value[0] as number, value[1] as number, value[2] as number);
}

/**
 * The `extensionsUsed` of a glTF file (binary `.glb`/`.vrm`, or `.gltf` JSON), read from its JSON
 * without parsing the rest. Bytes that are neither glb nor JSON: none (the loader reports them).
 */
export function gltfExtensionsUsed(bytes: ArrayBuffer): string[] {
  const view = new DataView(bytes);
  let text: string;
  if (bytes.byteLength >= 20 && view.getUint32(0, true) === 0x46546c67 /* "glTF" */) {
    const length = view.getUint32(12, true);
    if (view.getUint32(16, true) !== 0x4e4f534a /* "JSON" */ || 20 + length > bytes.byteLength) return [];
    text = new TextDecoder().decode(new Uint8Array(bytes, 20, length));
  } else text = new TextDecoder().decode(bytes);
  try {
    const used = (JSON.parse(text) as { extensionsUsed?: unknown }).extensionsUsed;
    return Array.isArray(used) ? used.filter((e): e is string => typeof e === 'string') : [];
  } catch {
    return [];
  }
}

/**
 * Loads and binds a head.
 * @param source URL of a `.glb`, or its bytes
 * @throws {HeadFormatError} naming the missing node or target, or when the file cannot be parsed
 */
export async function loadHead(
  source: string | ArrayBuffer,
  options: LoadHeadOptions = {},
): Promise<HeadRig> {
  const deformation = options.deformation ?? 'regions';
  if (!isDeformation(deformation))
    throw new HeadFormatError(
      `deformation must be "regions" or "sculpted", got ${JSON.stringify(deformation)}`,
    );
  const loader = withDecoders(new GLTFLoader());
  let gltf;
  let bytes: ArrayBuffer | null = null;
  let vrmUtils: typeof import('@pixiv/three-vrm').VRMUtils | null = null;
  const where = typeof source === 'string' ? source : (options.name ?? `${source.byteLength}-byte buffer`);
  try {
    if (typeof source === 'string') {
      // The bytes themselves, not three's FileLoader: they are the key of the solved-map cache.
      const res = await fetch(source);
      if (!res.ok) throw new Error(`HTTP ${res.status} ${res.statusText}`.trim());
      bytes = await res.arrayBuffer();
    } else bytes = source;
    // The file is fetched once; the KTX2 transcoder and three-vrm (42 kB) load only for files that use them.
    const used = gltfExtensionsUsed(bytes);
    if (used.includes('KHR_texture_basisu')) await withKtx2(loader);
    if (used.includes('VRMC_vrm') || used.includes('VRM')) {
      // VRM 0.x and 1.0 (three-vrm): the humanoid names the head, neck and eye bones.
      const { VRMLoaderPlugin, VRMUtils } = await import('@pixiv/three-vrm');
      vrmUtils = VRMUtils;
      loader.register((parser) => new VRMLoaderPlugin(parser));
    }
    gltf = await loader.parseAsync(
      bytes,
      typeof source === 'string' ? LoaderUtils.extractUrlBase(source) : '',
    );
  } catch (e) {
    throw new HeadFormatError(`cannot read head ${where}: ${e instanceof Error ? e.message : String(e)}`);
  }
  // Not an emoface head: an ARKit avatar, or a clear one-line error naming what is missing.
  if (!gltf.scene.getObjectByName(NODE_NAMES.face)) {
    const vrm = (gltf.userData as { vrm?: VRM }).vrm;
    let bones: AvatarBones = {};
    if (vrm) {
      if (vrm.meta.metaVersion === '0') vrmUtils?.rotateVRM0(vrm); // VRM 0.x faces −z; emoface's frame faces +z
      const h = vrm.humanoid;
      bones = {
        head: h.getRawBoneNode('head'),
        neck: h.getRawBoneNode('neck'),
        eyeLeft: h.getRawBoneNode('leftEye'),
        eyeRight: h.getRawBoneNode('rightEye'),
      };
    }
    if (sceneArkitShapes(gltf.scene).size > 0) {
      const given = options.arkitMap ?? embeddedArkitMap(gltf.scene);
      if (given !== undefined) return bindArkitHead(gltf.scene, given, bones);
      // No map in the file: solve it here, once per file content.
      const solved = await arkitMapAtLoad(gltf.scene, bytes, where);
      const rig = bindArkitHead(gltf.scene, solved.json, bones);
      return { ...rig, arkit: { ...rig.arkit!, solved: { from: solved.from, ms: solved.ms } } };
    }
    if (vrm)
      throw new HeadFormatError(
        'VRM file has no perfect-sync ARKit blendshapes (jawOpen, mouthSmileLeft, …) and no emoface rig: rig its face in the rig editor (rig.html)',
      );
    throw new HeadFormatError(
      'head file has neither an emoface rig (a "Face" mesh with the Table 1 targets) nor ARKit blendshapes (jawOpen, mouthSmileLeft, …): rig it in the rig editor (rig.html)',
    );
  }
  let rig = bindHead(gltf.scene);
  if (deformation === 'sculpted') {
    const companion = options.sculpted ?? (typeof source === 'string' ? sculptedUrl(source) : undefined);
    if (companion === undefined)
      throw new HeadFormatError(
        'deformation "sculpted" for a head given as bytes needs options.sculpted (the companion .sculpted.glb URL or bytes)',
      );
    rig = await attachSculpted(rig, companion);
  }
  const extras = (rig.root.getObjectByName(NODE_NAMES.head)?.userData as { emoface?: { skin?: unknown } })
    .emoface;
  const skin = await loadSkinShading(gltf.parser, rig.faceMeshes, extras?.skin);
  return skin ? { ...rig, skin } : rig;
}

/**
 * Binds an already-parsed glTF scene (as from GLTFLoader) into a {@link HeadRig}.
 * @throws {HeadFormatError} naming what is missing
 */
export function bindHead(scene: Object3D): HeadRig {
  const need = <T extends Object3D>(name: string): T => {
    const o = scene.getObjectByName(name);
    if (!o) throw new HeadFormatError(`head file has no node "${name}"`);
    return o as T;
  };
  const headNode = need<Object3D>(NODE_NAMES.head);
  const faceNode = need<Object3D>(NODE_NAMES.face);
  const eyes = { left: need<Object3D>(NODE_NAMES.eyeLeft), right: need<Object3D>(NODE_NAMES.eyeRight) };
  const faceMeshes: Mesh[] = [];
  faceNode.traverse((o) => {
    if ((o as Mesh).isMesh) faceMeshes.push(o as Mesh);
  });
  if (faceMeshes.length === 0) throw new HeadFormatError(`head file: node "${NODE_NAMES.face}" has no mesh`);

  const first = faceMeshes[0]!;
  const dict = first.morphTargetDictionary;
  if (!dict || !first.morphTargetInfluences)
    throw new HeadFormatError('head file: Face has no named morph targets (mesh.extras.targetNames)');
  const missing = REQUIRED_TARGETS.filter((n) => dict[n] === undefined);
  if (missing.length > 0) throw new HeadFormatError(`head file lacks morph target(s): ${missing.join(', ')}`);
  const targetNames = Object.keys(dict).sort((a, b) => dict[a]! - dict[b]!);
  const influences = first.morphTargetInfluences;
  for (const m of faceMeshes) {
    const d = m.morphTargetDictionary;
    const same =
      d !== undefined &&
      Object.keys(d).length === targetNames.length &&
      targetNames.every((n, i) => d[n] === i);
    if (!same)
      throw new HeadFormatError(
        `head file: primitive "${m.name}" of Face has different morph targets from the first`,
      );
    m.morphTargetInfluences = influences; // one array for all primitives: one write per frame
  }
  influences.fill(0);

  const extras = (headNode.userData as { emoface?: { pivots?: Record<string, unknown> } }).emoface;
  if (!extras?.pivots) throw new HeadFormatError('head file: node "Head" has no extras.emoface.pivots');
  const pivots: HeadPivots = {
    neck: vec(extras.pivots['neck'], 'pivots.neck'),
    eyeLeft: vec(extras.pivots['eyeLeft'], 'pivots.eyeLeft'),
    eyeRight: vec(extras.pivots['eyeRight'], 'pivots.eyeRight'),
  };

  // root (at the neck pivot, rotates) → head node (offset back by the pivot).
  const root = new Group();
  root.name = 'HeadPivot';
  root.position.copy(pivots.neck);
  headNode.removeFromParent();
  headNode.position.sub(pivots.neck);
  root.add(headNode);

  return {
    root,
    faceMeshes,
    influences,
    basisIndex: Int32Array.from(BASIS_TARGETS, (n) => dict[n]!),
    expressionIndex: new Map(EXPRESSION_TARGETS.map((n) => [n, dict[n]!])),
    blinkIndex: { left: dict[BLINK_TARGETS.left]!, right: dict[BLINK_TARGETS.right]! },
    eyes,
    pivots,
    targetNames,
  };
}

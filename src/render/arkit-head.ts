/**
 * Binding an ARKit avatar (a glTF whose meshes carry ARKit-named morph targets, usually a full body
 * with a skeleton) into a {@link HeadRig}: the fitted map drives the ARKit weights of every mesh that
 * has them, `eyeBlinkLeft/Right` blink, the eye bones (or eye meshes) gaze, and the head pose turns the
 * `Head` and `Neck` bones. The avatar keeps its own materials, textures and skinning; nothing is hidden.
 *
 * The avatar is placed so that the midpoint between its eyes is the world origin, as the bundled
 * heads are, so the camera presets (view.ts) frame its face exactly as theirs.
 */
import { Bone, Box3, Euler, Group, Mesh, Object3D, Quaternion, Vector3 } from 'three';
import { arkitName, parseArkitMap, type ArkitMap } from '../engine/index.js';
import { HeadFormatError, type HeadPivots, type HeadRig } from './head.js';

/** One mesh's ARKit targets: its influence array and, per map shape, the target index there (−1 none). */
interface ArkitMeshBinding {
  readonly influences: number[];
  readonly index: Int32Array;
  readonly blink: { readonly left: number; readonly right: number };
}

/** What the ARKit path of `apply.ts` needs. */
export interface ArkitBinding {
  readonly map: ArkitMap;
  readonly meshes: readonly ArkitMeshBinding[];
  /** Scratch: the map's weights this frame. */
  readonly weights: Float64Array;
  /** Head pose: bones turned, each by its share of the rotation (Neck 0.4, Head 0.6; or Head 1). */
  readonly poseBones: readonly TurnedBone[];
  /** The eyes, turned by the gaze. */
  readonly eyeBones: { readonly left: TurnedBone; readonly right: TurnedBone };
  /** The 18 anchors of the map (head frame, m, at rest), when the map names its mesh and vertices. */
  readonly anchors: readonly (readonly [number, number, number])[];
  /**
   * Present when the file embedded no map and it was solved at load (arkit-solve.ts): where the map
   * came from (`solved`, or a cache: `memory`, `browser-cache`) and how long that took (ms).
   */
  readonly solved?: { readonly from: 'solved' | 'memory' | 'browser-cache'; readonly ms: number };
}

/** A node turned in the world frame about its own origin, on top of its rest rotation. */
export interface TurnedBone {
  readonly bone: Object3D;
  readonly share: number;
  readonly rest: Quaternion;
  /** The parent's world rotation at rest, to turn in the world frame. */
  readonly parentRest: Quaternion;
}

/** Named nodes from a format that knows them (VRM's humanoid), used before the name patterns. */
export interface AvatarBones {
  readonly head?: Object3D | null;
  readonly neck?: Object3D | null;
  readonly eyeLeft?: Object3D | null;
  readonly eyeRight?: Object3D | null;
}

/** The ARKit morph target names found in a scene (canonical spelling), for detection. */
export function sceneArkitShapes(scene: Object3D): Set<string> {
  const found = new Set<string>();
  scene.traverse((o) => {
    const d = (o as Mesh).morphTargetDictionary;
    if ((o as Mesh).isMesh && d)
      for (const n of Object.keys(d)) {
        const a = arkitName(n);
        if (a) found.add(a);
      }
  });
  return found;
}

/** The fitted map stored in the file (`extras.emoface.arkitMap` of any node), or undefined. */
export function embeddedArkitMap(scene: Object3D): unknown {
  let map: unknown;
  scene.traverse((o) => {
    const e = (o.userData as { emoface?: { arkitMap?: unknown } }).emoface;
    if (map === undefined && e?.arkitMap !== undefined) map = e.arkitMap;
  });
  return map;
}

const BONE_PATTERNS = {
  head: /(^|[^a-z])head$/i,
  neck: /(^|[^a-z])neck$/i,
  eyeLeft: /(left_?eye|eye_?l(eft)?|eye\.l)$/i,
  eyeRight: /(right_?eye|eye_?r(ight)?|eye\.r)$/i,
};

function findByName(scene: Object3D, re: RegExp, bonesOnly: boolean): Object3D | undefined {
  let hit: Object3D | undefined;
  scene.traverse((o) => {
    if (!hit && re.test(o.name.replace(/^mixamorig:?/i, '')) && (!bonesOnly || (o as Bone).isBone)) hit = o;
  });
  return hit;
}

const _v = new Vector3();
const _box = new Box3();

/**
 * Binds an ARKit avatar.
 * @param map the fitted map (JSON as `npm run retarget` writes it); default: the one embedded in the file
 * @throws {HeadFormatError} when the map is missing or does not fit the avatar's shapes
 */
export function bindArkitHead(scene: Object3D, map?: unknown, bones: AvatarBones = {}): HeadRig {
  const json = map ?? embeddedArkitMap(scene);
  if (json === undefined)
    throw new HeadFormatError(
      'avatar has ARKit blendshapes but no fitted map: run `npm run -s retarget -- <avatar.glb> --embed` (or open it in the rig editor)',
    );
  let fitted: ArkitMap;
  try {
    fitted = parseArkitMap(json);
  } catch (e) {
    throw new HeadFormatError(e instanceof Error ? e.message : String(e));
  }
  scene.updateMatrixWorld(true);

  // Meshes with ARKit targets, each with its own influences (skinned exports split head, teeth, eyes).
  const meshes: ArkitMeshBinding[] = [];
  const faceMeshes: Mesh[] = [];
  scene.traverse((o) => {
    const m = o as Mesh;
    if (!m.isMesh || !m.morphTargetDictionary || !m.morphTargetInfluences) return;
    const byArkit = new Map<string, number>();
    for (const [n, i] of Object.entries(m.morphTargetDictionary)) {
      const a = arkitName(n);
      if (a) byArkit.set(a, i);
    }
    if (byArkit.size === 0) return;
    faceMeshes.push(m);
    m.morphTargetInfluences.fill(0);
    meshes.push({
      influences: m.morphTargetInfluences,
      index: Int32Array.from(fitted.shapes, (s) => byArkit.get(s) ?? -1),
      blink: { left: byArkit.get('eyeBlinkLeft') ?? -1, right: byArkit.get('eyeBlinkRight') ?? -1 },
    });
  });
  const missing = fitted.shapes.filter((_, k) => meshes.every((b) => b.index[k] === -1));
  if (missing.length > 0)
    throw new HeadFormatError(
      `ARKit map drives shape(s) the avatar lacks: ${missing.join(', ')}; refit it with npm run retarget`,
    );

  // Eyes: eye bones, else meshes named like eyes; their centres are the eyeball centres.
  const eyeNode = (side: 'eyeLeft' | 'eyeRight') =>
    findByName(scene, BONE_PATTERNS[side], true) ?? findByName(scene, BONE_PATTERNS[side], false);
  const eyeL = bones.eyeLeft ?? eyeNode('eyeLeft'),
    eyeR = bones.eyeRight ?? eyeNode('eyeRight');
  if (!eyeL || !eyeR)
    throw new HeadFormatError(
      'avatar has no eye bones or eye meshes (LeftEye/RightEye, EyeLeft/EyeRight): cannot find the face; rig it in the rig editor',
    );
  const centre = (o: Object3D) => {
    if ((o as Mesh).isMesh) return _box.setFromObject(o).getCenter(new Vector3());
    return o.getWorldPosition(new Vector3());
  };
  const cl = centre(eyeL),
    cr = centre(eyeR);
  // The character's left is +x; some exports swap the names' sense.
  const [left, right, lo, ro] = cl.x >= cr.x ? [cl, cr, eyeL, eyeR] : [cr, cl, eyeR, eyeL];
  const mid = left.clone().add(right).multiplyScalar(0.5);

  const headBone =
    findByName(scene, BONE_PATTERNS.head, true) ?? findByName(scene, BONE_PATTERNS.head, false);
  const neckBone = findByName(scene, BONE_PATTERNS.neck, true);
  const neckWorld = headBone
    ? headBone.getWorldPosition(new Vector3())
    : mid.clone().add(_v.set(0, -0.09, -0.03));
  const rel = (p: Vector3) => p.clone().sub(mid);
  const pivots: HeadPivots = { neck: rel(neckWorld), eyeLeft: rel(left), eyeRight: rel(right) };

  // root sits at the neck pivot (head frame) and holds the scene shifted so the eyes' midpoint is 0.
  const root = new Group();
  root.name = 'HeadPivot';
  root.position.copy(pivots.neck);
  scene.removeFromParent();
  scene.position.sub(neckWorld);
  root.add(scene);
  root.updateMatrixWorld(true);

  const turned = (b: Object3D, share: number): TurnedBone => {
    const parentRest = new Quaternion();
    b.parent?.getWorldQuaternion(parentRest);
    return { bone: b, share, rest: b.quaternion.clone(), parentRest };
  };
  const poseBones = headBone
    ? neckBone
      ? [turned(neckBone, 0.4), turned(headBone, 0.6)]
      : [turned(headBone, 1)]
    : [];
  const anchors = mapAnchors(json, faceMeshes);
  const arkit: ArkitBinding = {
    anchors,
    map: fitted,
    meshes,
    weights: new Float64Array(fitted.shapes.length),
    poseBones,
    eyeBones: { left: turned(lo, 1), right: turned(ro, 1) },
  };
  const first = faceMeshes[0]!;
  return {
    root,
    faceMeshes,
    influences: first.morphTargetInfluences!,
    basisIndex: new Int32Array(54).fill(-1),
    expressionIndex: new Map(),
    blinkIndex: { left: -1, right: -1 },
    eyes: { left: lo, right: ro },
    pivots,
    targetNames: Object.keys(first.morphTargetDictionary!),
    arkit,
  };
}

/** The map's anchors (`anchors[feature].vertex` on mesh `source.mesh`) at rest, world = head frame. */
function mapAnchors(json: unknown, meshes: readonly Mesh[]): [number, number, number][] {
  const j = json as { source?: { mesh?: unknown }; anchors?: Record<string, { vertex?: unknown }> };
  const mesh = meshes.find((m) => m.name === j.source?.mesh) ?? meshes[0];
  if (!mesh || !j.anchors) return [];
  const pos = mesh.geometry.getAttribute('position');
  const out: [number, number, number][] = [];
  for (const a of Object.values(j.anchors)) {
    const v = a.vertex;
    if (typeof v !== 'number' || v < 0 || v >= pos.count) return [];
    _v.fromBufferAttribute(pos, v).applyMatrix4(mesh.matrixWorld);
    out.push([_v.x, _v.y, _v.z]);
  }
  return out.length === 18 ? out : [];
}

const _e = new Euler();
const _q = new Quaternion();
const _p = new Quaternion();

/** Turns a node in the world frame by the rotation (renderer frame, Euler YXZ, radians) × its share. */
export function turnBone(b: TurnedBone, pitch: number, yaw: number, roll: number): void {
  // local = parentRest⁻¹ · q_world · parentRest · rest: a rotation in the world frame about the bone.
  _q.setFromEuler(_e.set(pitch * b.share, yaw * b.share, roll * b.share, 'YXZ'));
  _p.copy(b.parentRest).invert().multiply(_q).multiply(b.parentRest);
  b.bone.quaternion.copy(_p).multiply(b.rest);
}

/** Turns the pose bones by a head rotation (renderer frame, Euler YXZ), each by its share. */
export function poseArkitHead(binding: ArkitBinding, pitch: number, yaw: number, roll: number): void {
  for (const b of binding.poseBones) turnBone(b, pitch, yaw, roll);
}

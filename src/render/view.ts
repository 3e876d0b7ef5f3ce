/**
 * Camera presets of the paper: 1 m or 3 m, frontal or lateral (90°).
 *
 * The camera looks at {@link VIEW_TARGET} (a point inside the head, 3 cm below and 6 cm behind the eyes,
 * near the head's centre, so the lateral view is centred like the frontal one) from `distance` metres. `yaw` is the camera's angle around the head's vertical axis: 0 = frontal (camera on +z),
 * +90° = lateral from the character's left (+x) side, which the paper's "lateral" view uses here.
 */
import { PerspectiveCamera, Vector3 } from 'three';

/** Fixed vertical field of view (degrees) for every preset, so 1 m and 3 m differ in apparent size only. */
export const FIELD_OF_VIEW_DEG = 25;

/**
 * Point the camera aims at, head frame (m): midline, 3 cm below the eyes and 6 cm behind them (the eyeball
 * centres are the origin; the face spans about +3 … −17 cm in z). Distances are measured to this point.
 */
export const VIEW_TARGET: readonly [number, number, number] = [0, -0.03, -0.06];

/** Named view directions. */
export type ViewName = 'frontal' | 'lateral';

/** Camera yaw (radians) per named view. Lateral = +90°, the character's left side. */
export const VIEW_YAW: Readonly<Record<ViewName, number>> = Object.freeze({
  frontal: 0,
  lateral: Math.PI / 2,
});

/** A view: distance (m, camera to {@link VIEW_TARGET}) and either a named view or a yaw (radians). */
export type ViewSpec =
  | { readonly distance: number; readonly view: ViewName }
  | { readonly distance: number; readonly yaw: number };

/** The paper's distances (m). */
export const PAPER_DISTANCES = Object.freeze([1, 3] as const);

/**
 * Places `camera` for a view. `target` is the world position of {@link VIEW_TARGET}.
 * @throws Error when distance is not a positive finite number or the view name is unknown
 */
export function placeCamera(camera: PerspectiveCamera, spec: ViewSpec, target: Vector3): void {
  if (!(spec.distance > 0) || !Number.isFinite(spec.distance))
    throw new Error(`view distance must be > 0 m, got ${spec.distance}`);
  let yaw: number;
  if ('view' in spec) {
    const y = VIEW_YAW[spec.view];
    if (y === undefined) throw new Error(`unknown view "${String(spec.view)}"; use frontal or lateral`);
    yaw = y;
  } else {
    yaw = spec.yaw;
  }
  camera.position.set(
    target.x + spec.distance * Math.sin(yaw),
    target.y,
    target.z + spec.distance * Math.cos(yaw),
  );
  camera.up.set(0, 1, 0);
  camera.lookAt(target);
  camera.near = Math.max(0.01, spec.distance - 0.5);
  camera.far = spec.distance + 0.5;
  camera.updateProjectionMatrix();
}

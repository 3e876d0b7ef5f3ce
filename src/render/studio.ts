/**
 * The `studio` light rig: a portrait light. A warm key from the upper front right (the viewer's left in
 * a frontal view) casts soft shadows of the head onto itself (under the brows, beside the nose, under the
 * lips and in the mouth); a cool, weaker fill from the other side opens those shadows without removing
 * them; a rim from behind separates the head from the background; a dim hemisphere light (a bright
 * ceiling, a darker floor) is the ambient. Speculars come from the three direction lights and from an
 * environment (./studio-environment.ts, set by ./light.ts as `scene.environment`): the room that gives
 * that ambient, the key's softbox (the eyes' catchlight, a soft sheen on forehead and nose) and a strip
 * behind the head. On the head's materials the environment lights the speculars only (the diffuse light
 * stays the lights', which the shadows shape). It is prefiltered on the CPU into a tiny cube; three's
 * PMREMGenerator took about 7 s on SwiftShader before the first frame (see docs/rendering.md).
 * Intensities are in three's physically based units (r155+); directions are fixed in world space, with
 * the head at the origin (see `VIEW_TARGET`).
 */
import { DirectionalLight, Group, HemisphereLight } from 'three';

/** Studio settings: numbers a reader may want to tune, in one place. */
export const STUDIO = Object.freeze({
  /** Key light: colour, intensity, direction (towards the light, from the head). */
  key: { color: 0xfff0e2, intensity: 3.0, direction: [0.5, 0.8, 0.5] as const },
  /** Fill light (no shadows). */
  fill: { color: 0xe3ebff, intensity: 0.45, direction: [-0.9, 0.05, 0.6] as const },
  /** Rim light from behind (no shadows). */
  rim: { color: 0xffffff, intensity: 1.2, direction: [-0.25, 0.6, -1] as const },
  /** Shadow map of the key: size (texels, square), half-width of its frustum (m), PCF radius (texels). */
  shadow: { mapSize: 768, halfWidth: 0.15, radius: 4.5, bias: -0.0002, normalBias: 0.0008 },
  /** Ambient: hemisphere light sky and ground colours and intensity. */
  ambient: { sky: 0xf4f1ec, ground: 0x6b6259, intensity: 0.85 },
  /**
   * Factor on the eyeballs' ambient (hemisphere) light, 0…1: the brow, lids and nose hide about half the
   * sky from the exposed sclera (./eye-occlusion.ts).
   */
  eyeAmbientOcclusion: 0.5,
  /** Factor on the environment's radiance (./studio-environment.ts): 1 = as specified there. */
  environmentIntensity: 1,
  /** Tone mapping exposure (Khronos PBR Neutral tone mapping). */
  exposure: 1,
});

/** Distance (m) at which the directional lights sit from the head; only the shadow camera cares. */
const LIGHT_DISTANCE = 1.5;

function directional(spec: { color: number; intensity: number; direction: readonly number[] }) {
  const l = new DirectionalLight(spec.color, spec.intensity);
  const [x, y, z] = spec.direction as [number, number, number];
  l.position.set(x, y, z).normalize().multiplyScalar(LIGHT_DISTANCE);
  return l;
}

/** Creates the studio light rig (add the group to the scene). The key casts shadows. */
export function createStudioLights(): Group {
  const g = new Group();
  g.name = 'StudioLights';
  const key = directional(STUDIO.key);
  key.name = 'Key';
  key.castShadow = true;
  const s = STUDIO.shadow;
  key.shadow.mapSize.set(s.mapSize, s.mapSize);
  key.shadow.radius = s.radius;
  key.shadow.bias = s.bias;
  key.shadow.normalBias = s.normalBias;
  const cam = key.shadow.camera;
  cam.left = cam.bottom = -s.halfWidth;
  cam.right = cam.top = s.halfWidth;
  cam.near = LIGHT_DISTANCE - 0.3;
  cam.far = LIGHT_DISTANCE + 0.3;
  cam.updateProjectionMatrix();
  const fill = directional(STUDIO.fill);
  fill.name = 'Fill';
  const rim = directional(STUDIO.rim);
  rim.name = 'Rim';
  const a = STUDIO.ambient;
  const ambient = new HemisphereLight(a.sky, a.ground, a.intensity);
  ambient.name = 'Ambient';
  for (const l of [ambient, key, fill, rim]) g.add(l);
  return g;
}

/**
 * Default lighting: warm key from upper front-left, cool fill from the right, a rim light from behind
 * and a hemisphere light. Intensities are for three's physically based units (r155+).
 */
import { DirectionalLight, Group, HemisphereLight } from 'three';

/** Creates the default light rig (add the group to the scene). Directions are fixed in world space. */
export function createDefaultLights(): Group {
  const g = new Group();
  g.name = 'DefaultLights';
  const hemi = new HemisphereLight(0xe8eeff, 0x5a4a40, 0.9);
  const key = new DirectionalLight(0xfff1e6, 2.4);
  key.position.set(0.6, 0.7, 1);
  const fill = new DirectionalLight(0xdde6ff, 0.9);
  fill.position.set(-0.9, 0.1, 0.6);
  const rim = new DirectionalLight(0xffffff, 1.2);
  rim.position.set(0.2, 0.6, -1);
  for (const l of [hemi, key, fill, rim]) g.add(l);
  return g;
}

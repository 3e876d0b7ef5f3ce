/**
 * three.js side of the rig editor (rig.html): shows plain triangle meshes (positions written by the
 * caller), a heat map of weights as vertex colours, anchor markers, orbit controls and surface picking.
 * Knows nothing of rigs: the caller passes arrays. The caller owns time: `render()` draws one frame.
 */
import {
  AxesHelper,
  BufferAttribute,
  BufferGeometry,
  Color,
  DoubleSide,
  Mesh,
  MeshStandardMaterial,
  PerspectiveCamera,
  Raycaster,
  RepeatWrapping,
  SRGBColorSpace,
  Scene,
  SphereGeometry,
  Texture,
  Vector2,
  Vector3,
  WebGLRenderer,
  MeshBasicMaterial,
  Group,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { createLightRig } from './light.js';
import { editorSkin, type EditorSkinInput } from './editor-skin.js';
import type { SkinShading } from './skin.js';
import { decodeKtx2, detectTextureSupport } from './decoders.js';
import { FIELD_OF_VIEW_DEG, placeCamera } from './view.js';

/** One mesh to show: positions (m, xyz), triangles (null = non-indexed), RGBA base colour. */
export interface EditorMeshInput {
  readonly positions: Float32Array;
  readonly indices: Uint32Array | null;
  readonly color: readonly [number, number, number, number];
  /** Per-vertex linear RGB (glTF COLOR_0), multiplied with `color`; null = none. */
  readonly vertexColors?: Float32Array | null;
}

/** A mesh's own base colour texture: its uvs (TEXCOORD_0) and the encoded image (png, jpeg, webp, ktx2). */
export interface EditorTextureInput {
  readonly uvs: Float32Array;
  readonly bytes: Uint8Array;
  readonly mimeType: string;
}

/** An anchor marker. */
export interface EditorMarker {
  readonly position: readonly [number, number, number];
  /** CSS hex colour, e.g. 0xff3b30. */
  readonly color: number;
  readonly selected: boolean;
}

/** Where a pick met the surface: mesh index, triangle corner indices and the point (m). */
export interface EditorPick {
  readonly mesh: number;
  readonly point: [number, number, number];
}

/** The editor view. */
export interface EditorView {
  setMeshes(meshes: readonly EditorMeshInput[]): void;
  /** Replaces the shown positions of mesh `i` (same length as given to setMeshes). */
  setPositions(i: number, positions: Float32Array): void;
  /** Heat map of weights in [0, 1] on mesh `i` (null = plain colour). */
  setHeat(i: number, weights: Float32Array | null): void;
  setMarkers(markers: readonly EditorMarker[]): void;
  /**
   * Shows mesh `i` with the skin detail and expression wrinkles of a head from the heads build (resolves
   * once the images are decoded); hidden while a heat map is shown.
   */
  setSkin(i: number, skin: EditorSkinInput): Promise<void>;
  /**
   * Shows mesh `i` with its own base colour texture (resolves once the image is decoded: by the browser,
   * KTX2 by the page's Basis transcoder); hidden while a heat map is shown on it.
   */
  setTexture(i: number, texture: EditorTextureInput): Promise<void>;
  /** The wrinkles of a feature field (54 numbers, Table 1 frame `[z, x, y]`, m) on every skin set. */
  setWrinkles(field: ArrayLike<number>): void;
  /** Points the camera at `target` from +z at `distance` (m). */
  frame(target: readonly [number, number, number], distance: number, yawDeg?: number): void;
  /**
   * The front-most surface point under a canvas pixel (CSS px from the canvas's top left) on meshes
   * `0 … pickable − 1` (default all; the others, e.g. eyeballs, are seen through), or null.
   */
  pick(x: number, y: number, pickable?: number): EditorPick | null;
  /** Canvas pixel (CSS px from the top left) of a point (m). */
  project(p: readonly [number, number, number]): [number, number];
  setSize(width: number, height: number): void;
  render(): void;
  /** Called after the user orbits (so the caller can redraw). */
  onChange: (() => void) | null;
  dispose(): void;
}

/** Heat colour for a weight in (0, 1]: blue (low) → green → yellow → red (1). */
export function heatColor(w: number, out: Color): Color {
  const t = Math.min(1, w);
  return out.setHSL((1 - t) * 0.66, 0.9, 0.5, SRGBColorSpace);
}

const _c = new Color();

/** Creates the editor view on a canvas. */
export function createEditorView(
  canvas: HTMLCanvasElement,
  options: { preserveDrawingBuffer?: boolean } = {},
): EditorView {
  const renderer = new WebGLRenderer({
    canvas,
    antialias: true,
    preserveDrawingBuffer: options.preserveDrawingBuffer ?? false,
  });
  detectTextureSupport(renderer); // KTX2 textures transcode to this GPU's formats
  renderer.outputColorSpace = SRGBColorSpace;
  renderer.setPixelRatio(typeof window !== 'undefined' ? window.devicePixelRatio : 1);
  const scene = new Scene();
  scene.background = new Color(0x808080);
  // The studio preset every page uses (src/render/light.ts).
  const light = createLightRig(renderer, scene);
  const axes = new AxesHelper(0.05);
  scene.add(axes);
  const camera = new PerspectiveCamera(FIELD_OF_VIEW_DEG, 1, 0.005, 100);
  const controls = new OrbitControls(camera, canvas);
  controls.enableDamping = false;
  const group = new Group();
  scene.add(group);
  const markers = new Group();
  scene.add(markers);
  let meshes: Mesh[] = [];
  let bases: Float32Array[] = [];
  let skins = new Map<Mesh, SkinShading>();
  let textures = new Map<Mesh, Texture>();
  const heated = new Set<Mesh>();
  let wrinkleField: ArrayLike<number> = [];
  const raycaster = new Raycaster();
  const ndc = new Vector2();
  const markerGeometry = new SphereGeometry(1, 12, 8);
  let markerSize = 0.0022;

  const view: EditorView = {
    onChange: null,
    setMeshes(list) {
      for (const m of meshes) {
        m.geometry.dispose();
        (m.material as MeshStandardMaterial).dispose();
      }
      group.clear();
      skins = new Map();
      for (const t of textures.values()) t.dispose();
      textures = new Map();
      heated.clear();
      // glTF base colour factors and COLOR_0 are linear already.
      bases = list.map((l) => {
        const out = new Float32Array(l.positions.length);
        const vc = l.vertexColors;
        for (let v = 0; v < out.length / 3; v++)
          for (let k = 0; k < 3; k++) out[3 * v + k] = l.color[k]! * (vc ? vc[3 * v + k]! : 1);
        return out;
      });
      meshes = list.map((l, i) => {
        const g = new BufferGeometry();
        g.setAttribute('position', new BufferAttribute(l.positions.slice(), 3));
        if (l.indices) g.setIndex(new BufferAttribute(l.indices, 1));
        g.setAttribute('color', new BufferAttribute(bases[i]!.slice(), 3));
        g.computeVertexNormals();
        g.computeBoundingSphere();
        const m = new Mesh(
          g,
          new MeshStandardMaterial({ vertexColors: true, roughness: 0.7, side: DoubleSide }),
        );
        group.add(m);
        return m;
      });
      // Each new mesh (the light rig prepares an object once: the group would be skipped after the first head).
      for (const m of meshes) light.prepare(m);
    },
    setPositions(i, positions) {
      const m = meshes[i];
      if (!m) return;
      const a = m.geometry.getAttribute('position') as BufferAttribute;
      (a.array as Float32Array).set(positions);
      a.needsUpdate = true;
      m.geometry.computeVertexNormals();
      m.geometry.computeBoundingSphere();
    },
    setHeat(i, weights) {
      const m = meshes[i];
      if (!m) return;
      const a = m.geometry.getAttribute('color') as BufferAttribute;
      const arr = a.array as Float32Array;
      const b = bases[i]!;
      if (!weights) arr.set(b);
      else
        for (let v = 0; v < arr.length / 3; v++) {
          if (!(weights[v]! > 0)) {
            arr.set(b.subarray(3 * v, 3 * v + 3), 3 * v); // unweighted: the surface's own colour
            continue;
          }
          const c = heatColor(weights[v]!, _c);
          arr[3 * v] = c.r;
          arr[3 * v + 1] = c.g;
          arr[3 * v + 2] = c.b;
        }
      a.needsUpdate = true;
      if (weights) heated.add(m);
      else heated.delete(m);
      skins.get(m)?.setDetail(!weights);
      const tex = textures.get(m);
      if (tex) {
        const mat = m.material as MeshStandardMaterial;
        mat.map = weights ? null : tex;
        mat.needsUpdate = true;
      }
    },
    async setTexture(i, input) {
      const m = meshes[i];
      if (!m) return;
      const tex =
        input.mimeType === 'image/ktx2'
          ? await decodeKtx2(input.bytes)
          : new Texture(
              // As three's ImageBitmapLoader (GLTFLoader): the image's own values, no colour conversion.
              await createImageBitmap(new Blob([input.bytes as BlobPart], { type: input.mimeType }), {
                premultiplyAlpha: 'none',
                colorSpaceConversion: 'none',
              }),
            );
      if (meshes[i] !== m) return; // meshes replaced meanwhile
      tex.flipY = false; // glTF's uv origin
      tex.colorSpace = SRGBColorSpace;
      tex.wrapS = tex.wrapT = RepeatWrapping;
      tex.needsUpdate = true;
      m.geometry.setAttribute('uv', new BufferAttribute(input.uvs, 2));
      textures.set(m, tex);
      const mat = m.material as MeshStandardMaterial;
      if (!heated.has(m)) mat.map = tex;
      mat.needsUpdate = true;
    },
    async setSkin(i, input) {
      const m = meshes[i];
      if (!m) return;
      const skin = await editorSkin(m, input);
      if (meshes[i] !== m) return; // meshes replaced meanwhile
      skins.set(m, skin);
      skin.setDetail(!heated.has(m));
      skin.update(wrinkleField);
    },
    setWrinkles(field) {
      wrinkleField = field;
      for (const skin of skins.values()) skin.update(field);
    },
    setMarkers(list) {
      markers.clear();
      for (const mk of list) {
        const s = new Mesh(markerGeometry, new MeshBasicMaterial({ color: mk.color, depthTest: false }));
        s.renderOrder = 10;
        s.scale.setScalar(markerSize * (mk.selected ? 1.8 : 1));
        s.position.set(mk.position[0], mk.position[1], mk.position[2]);
        markers.add(s);
      }
    },
    frame(target, distance, yawDeg = 0) {
      const t = new Vector3(target[0], target[1], target[2]);
      placeCamera(camera, { distance, yaw: (yawDeg * Math.PI) / 180 }, t); // the viewer's presets' placement
      camera.near = distance / 100; // then room to zoom in and out
      camera.far = distance * 100;
      camera.updateProjectionMatrix();
      controls.target.copy(t);
      controls.update();
      markerSize = distance * 0.0028;
      axes.scale.setScalar(distance * 0.15);
    },
    pick(x, y, pickable = meshes.length) {
      const w = canvas.clientWidth || canvas.width,
        h = canvas.clientHeight || canvas.height;
      ndc.set((x / w) * 2 - 1, -(y / h) * 2 + 1);
      raycaster.setFromCamera(ndc, camera);
      const hit = raycaster.intersectObjects(meshes.slice(0, pickable), false)[0];
      if (!hit) return null;
      return { mesh: meshes.indexOf(hit.object as Mesh), point: [hit.point.x, hit.point.y, hit.point.z] };
    },
    project(p) {
      const v = new Vector3(p[0], p[1], p[2]).project(camera);
      const w = canvas.clientWidth || canvas.width,
        h = canvas.clientHeight || canvas.height;
      return [((v.x + 1) / 2) * w, ((1 - v.y) / 2) * h];
    },
    setSize(width, height) {
      renderer.setSize(width, height, false);
      camera.aspect = width / Math.max(1, height);
      camera.updateProjectionMatrix();
    },
    render() {
      renderer.render(scene, camera);
    },
    dispose() {
      controls.dispose();
      light.dispose();
      renderer.dispose();
    },
  };
  controls.addEventListener('change', () => {
    view.render();
    view.onChange?.();
  });
  return view;
}

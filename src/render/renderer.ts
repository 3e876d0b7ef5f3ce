/**
 * `createFaceRenderer`: owns a WebGLRenderer, scene, camera and light (a {@link LightPresetName}) for one
 * canvas, shows one head, and survives WebGL context loss. The caller owns time: call `render()` when
 * something changed.
 */
import { Color, PerspectiveCamera, SRGBColorSpace, Scene, Vector3, WebGLRenderer } from 'three';
import type { HeadRig } from './head.js';
import { createLightRig } from './light.js';
import { setSkinDetail } from './skin.js';
import type { LightPresetName } from './light-preset.js';
import { FIELD_OF_VIEW_DEG, VIEW_TARGET, placeCamera, type ViewSpec } from './view.js';
import { detectTextureSupport } from './decoders.js';

/** Options of {@link createFaceRenderer}. */
export interface FaceRendererOptions {
  /** Background colour (CSS hex number). Default 0x808080 (mid grey). */
  readonly background?: number;
  /** Device pixel ratio. Default: `window.devicePixelRatio` where there is a window, else 1. */
  readonly pixelRatio?: number;
  /** MSAA. Default true. */
  readonly antialias?: boolean;
  /** Light preset: `'studio'` (portrait light, the default) or `'flat'` (the original look). */
  readonly light?: LightPresetName;
  /** Initial view. Default `{ distance: 1, view: 'frontal' }`. */
  readonly view?: ViewSpec;
  /** Needed for `canvas.toDataURL()` screenshots. Default false. */
  readonly preserveDrawingBuffer?: boolean;
  /** Called after the context was restored and the frame redrawn. */
  readonly onContextRestored?: () => void;
  /** Called when the context is lost. */
  readonly onContextLost?: () => void;
}

/** A renderer for one face on one canvas. */
export interface FaceRenderer {
  readonly renderer: WebGLRenderer;
  readonly scene: Scene;
  readonly camera: PerspectiveCamera;
  /** Shows `head` (or nothing for null), replacing the previous one. */
  setHead(head: HeadRig | null): void;
  /** Moves the camera: `{ distance: 1 | 3, view: 'frontal' | 'lateral' }` or `{ distance, yaw }` (m, radians). */
  setView(view: ViewSpec): void;
  /** Switches the light preset (`'studio'` or `'flat'`). @throws Error naming an unknown preset. */
  setLight(light: LightPresetName): void;
  /** The light preset in use. */
  readonly light: LightPresetName;
  /** Resizes the drawing buffer (CSS pixels) and the camera aspect. */
  setSize(width: number, height: number): void;
  /** Draws one frame (no-op while the context is lost). */
  render(): void;
  /** True while the WebGL context is lost. */
  readonly contextLost: boolean;
  /** Removes listeners and frees GPU resources. */
  dispose(): void;
}

const _target = new Vector3();

/** Creates a {@link FaceRenderer} on `canvas` (size taken from its client size, or its width/height). */
export function createFaceRenderer(
  canvas: HTMLCanvasElement,
  options: FaceRendererOptions = {},
): FaceRenderer {
  const renderer = new WebGLRenderer({
    canvas,
    antialias: options.antialias ?? true,
    preserveDrawingBuffer: options.preserveDrawingBuffer ?? false,
  });
  detectTextureSupport(renderer); // KTX2 textures transcode to this GPU's formats
  renderer.outputColorSpace = SRGBColorSpace;
  renderer.setPixelRatio(options.pixelRatio ?? (typeof window !== 'undefined' ? window.devicePixelRatio : 1));

  const scene = new Scene();
  scene.background = new Color(options.background ?? 0x808080);
  const light = createLightRig(renderer, scene, options.light);
  const camera = new PerspectiveCamera(FIELD_OF_VIEW_DEG, 1, 0.01, 10);
  let head: HeadRig | null = null;
  let view: ViewSpec = options.view ?? { distance: 1, view: 'frontal' };
  let lost = false;
  // three renders the shadow maps before it sets up the frame's lights, so on a scene's first frame (and
  // the first frame after a new head or preset) the shadow depth programs are built for the previous
  // frame's lights (none at first) and built again on the next frame: on SwiftShader that is two extra
  // shader compiles (≈ 0.3–0.6 s) before the second image. Compiling the scene first sets up the lights,
  // so they are built once. The pixels are the same.
  let compile = true;
  const seenHeads = new WeakSet<object>();
  const seenLights = new Set<LightPresetName>();

  const updateCamera = () => {
    _target.set(VIEW_TARGET[0], VIEW_TARGET[1], VIEW_TARGET[2]);
    if (head) {
      head.root.updateWorldMatrix(true, true);
      // VIEW_TARGET is in the head frame; the head frame origin is root.position − pivot.
      _target.add(head.root.position).sub(head.pivots.neck);
    }
    placeCamera(camera, view, _target);
  };

  const api: FaceRenderer = {
    renderer,
    scene,
    camera,
    get contextLost() {
      return lost;
    },
    get light() {
      return light.preset;
    },
    setLight(next) {
      light.set(next);
      if (!seenLights.has(light.preset)) compile = true;
      // `flat` is the whole earlier look: its lights and the plain vertex-colour skin.
      if (head) setSkinDetail(head, light.preset !== 'flat');
    },
    setHead(next) {
      if (head) scene.remove(head.root);
      head = next;
      if (head) {
        if (!seenHeads.has(head)) compile = true;
        light.prepare(head.root);
        setSkinDetail(head, light.preset !== 'flat');
        scene.add(head.root);
      }
      updateCamera();
    },
    setView(next) {
      view = next;
      updateCamera();
    },
    setSize(width, height) {
      renderer.setSize(width, height, false);
      camera.aspect = width / Math.max(1, height);
      camera.updateProjectionMatrix();
    },
    render() {
      if (lost) return;
      if (compile) {
        renderer.compile(scene, camera);
        compile = false;
        seenLights.add(light.preset);
        if (head) seenHeads.add(head);
      }
      renderer.render(scene, camera);
    },
    dispose() {
      canvas.removeEventListener('webglcontextlost', onLost);
      canvas.removeEventListener('webglcontextrestored', onRestored);
      light.dispose();
      renderer.dispose();
    },
  };

  function onLost(e: Event): void {
    e.preventDefault(); // allow the browser to restore the context
    lost = true;
    options.onContextLost?.();
  }
  function onRestored(): void {
    lost = false;
    compile = true;
    light.restore();
    // three re-creates its GL state on restore; buffers and programs are re-uploaded on the next draw.
    api.render();
    options.onContextRestored?.();
  }
  canvas.addEventListener('webglcontextlost', onLost);
  canvas.addEventListener('webglcontextrestored', onRestored);

  api.setSize(canvas.clientWidth || canvas.width, canvas.clientHeight || canvas.height);
  updateCamera();
  return api;
}

/**
 * The shared stage behind every `<emoface-head>` on a page: one WebGL renderer on a detached canvas
 * (so one WebGL context however many heads there are; browsers allow only ~16 per page), one
 * `requestAnimationFrame` loop, and one loaded {@link HeadRig} per head URL (its geometry is uploaded
 * to the GPU once). Each frame every view advances its state, then each visible view writes its state
 * into its head, is drawn into the bottom-left corner of the shared canvas and copied into the view's
 * own 2D canvas. The loop stops, and the renderer is disposed, when the last view leaves.
 */
import {
  createFaceRenderer,
  loadHead,
  type FaceRenderer,
  type Deformation,
  type HeadRig,
  type LightPresetName,
  type ViewSpec,
} from '../render/index.js';

/** One element's view, as the stage sees it. */
export interface StageView {
  /** The 2D canvas the view is copied into; its width/height are device pixels. */
  readonly canvas: HTMLCanvasElement;
  /** False while the element is scrolled out of sight: its state advances but it is not drawn. */
  readonly visible: boolean;
  /** Advances the view's own clock and state by `dt` seconds. */
  step(dt: number): void;
  /** The head to draw now, or null (still loading, or none). */
  readonly head: HeadRig | null;
  /** Writes the view's current state into `head` (the rig is shared by every view of the same URL). */
  pose(head: HeadRig): void;
  readonly view: ViewSpec;
  /** CSS colour of the background. */
  readonly background: string;
  /** Light preset of the view. */
  readonly light: LightPresetName;
  /** Called when the shared renderer cannot be created (no WebGL). */
  fail(error: Error): void;
}

const heads = new Map<string, Promise<HeadRig>>();

/**
 * Loads the head at `url` once per page and deformation; later calls get the same rig. A failed load
 * is forgotten, so a later call retries.
 * @param deformation `regions` (default) or `sculpted` (fetches the head's `.sculpted.glb` companion too)
 */
export function loadSharedHead(url: string, deformation: Deformation = 'regions'): Promise<HeadRig> {
  const key = `${deformation} ${url}`;
  let p = heads.get(key);
  if (!p) {
    p = loadHead(url, { deformation });
    heads.set(key, p);
    p.catch(() => heads.delete(key));
  }
  return p;
}

/** The stage. One per page ({@link stage}); exported for tests and for documentation. */
export class SharedStage {
  readonly #views = new Set<StageView>();
  #face: FaceRenderer | null = null;
  #failed: Error | null = null;
  #raf = 0;
  #last: number | null = null;
  #width = 0;
  #height = 0;
  #disposeQueued = false;

  /** Number of views attached. */
  get size(): number {
    return this.#views.size;
  }

  /** True while a WebGL renderer exists. */
  get hasRenderer(): boolean {
    return this.#face !== null;
  }

  /** True while the animation loop is scheduled. */
  get running(): boolean {
    return this.#raf !== 0;
  }

  /** Attaches a view and starts the loop. */
  add(view: StageView): void {
    this.#views.add(view);
    if (this.#failed) view.fail(this.#failed);
    if (this.#raf === 0) {
      this.#last = null;
      this.#raf = requestAnimationFrame(this.#frame);
    }
  }

  /**
   * Detaches a view. With none left the loop stops at once; the renderer is disposed after the current
   * task unless a view came back in the meantime (an element moved in the DOM keeps the renderer).
   */
  remove(view: StageView): void {
    this.#views.delete(view);
    if (this.#views.size > 0) return;
    cancelAnimationFrame(this.#raf);
    this.#raf = 0;
    if (this.#disposeQueued) return;
    this.#disposeQueued = true;
    queueMicrotask(() => {
      this.#disposeQueued = false;
      if (this.#views.size === 0) this.dispose();
    });
  }

  /** Frees the renderer now (views stay attached; the next frame creates a new one). */
  dispose(): void {
    this.#face?.dispose();
    this.#face = null;
    this.#width = this.#height = 0;
  }

  /** Draws every visible view now (also called by the loop). */
  draw(): void {
    const face = this.#renderer();
    if (!face) return;
    let w = 0;
    let h = 0;
    const todo: StageView[] = [];
    for (const v of this.#views) {
      if (!v.visible || !v.head || v.canvas.width === 0 || v.canvas.height === 0) continue;
      todo.push(v);
      w = Math.max(w, v.canvas.width);
      h = Math.max(h, v.canvas.height);
    }
    if (todo.length === 0 || face.contextLost) return;
    if (w > this.#width || h > this.#height) {
      // Grow only (reallocating the drawing buffer every frame would be slow).
      this.#width = Math.max(w, this.#width);
      this.#height = Math.max(h, this.#height);
      face.setSize(this.#width, this.#height);
    }
    const gl = face.renderer.domElement;
    for (const v of todo) {
      const head = v.head!;
      const { width, height } = v.canvas;
      v.pose(head);
      face.setHead(head);
      face.setView(v.view);
      const bg = face.scene.background;
      if (bg && 'setStyle' in bg) bg.setStyle(v.background);
      if (face.light !== v.light) face.setLight(v.light);
      face.camera.aspect = width / height;
      face.camera.updateProjectionMatrix();
      face.renderer.setViewport(0, 0, width, height);
      face.render();
      const ctx = v.canvas.getContext('2d');
      // The viewport is the bottom-left corner of the drawing buffer; copy it before the next draw.
      ctx?.drawImage(gl, 0, gl.height - height, width, height, 0, 0, width, height);
    }
    face.setHead(null);
  }

  #renderer(): FaceRenderer | null {
    if (this.#face || this.#failed) return this.#face;
    try {
      const canvas = document.createElement('canvas');
      canvas.width = canvas.height = 1;
      this.#face = createFaceRenderer(canvas, { pixelRatio: 1, onContextRestored: () => this.draw() });
    } catch (e) {
      this.#failed = new Error(
        `<emoface-head>: cannot create a WebGL renderer (${e instanceof Error ? e.message : String(e)})`,
      );
      for (const v of this.#views) v.fail(this.#failed);
    }
    return this.#face;
  }

  readonly #frame = (ts: number): void => {
    this.#raf = requestAnimationFrame(this.#frame);
    const dt = this.#last === null ? 0 : Math.min(0.1, Math.max(0, (ts - this.#last) / 1000));
    this.#last = ts;
    for (const v of this.#views) v.step(dt);
    this.draw();
  };
}

let shared: SharedStage | null = null;

/** The page's stage, created on first use. */
export function stage(): SharedStage {
  shared ??= new SharedStage();
  return shared;
}

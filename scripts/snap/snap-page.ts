/**
 * Page behind scripts/snap-head.ts: exposes `window.snap(options)` which loads a head, applies an
 * expression and idle pose, draws one frame and resolves when it is on the canvas.
 */
import { expressionVectors, FEATURES } from '../../src/engine/index.js';
import {
  applyFeatureDisplacements,
  applyIdle,
  createFaceRenderer,
  loadHead,
  type HeadRig,
} from '../../src/render/index.js';

/** What to draw. */
export interface SnapOptions {
  readonly head: string;
  readonly expression?: string;
  readonly intensity?: number;
  readonly distance?: number;
  readonly view?: 'frontal' | 'lateral';
  readonly yaw?: number;
  readonly blink?: number;
  readonly eyeYaw?: number;
  readonly eyePitch?: number;
  readonly headYaw?: number;
  /** Shifts the camera down by this much (m) so a close-up can frame the mouth. */
  readonly targetY?: number;
}

const canvas = document.getElementById('c') as HTMLCanvasElement;
const fr = createFaceRenderer(canvas, { pixelRatio: 1, preserveDrawingBuffer: true });
const heads = new Map<string, HeadRig>();
const field = new Float64Array(54);

async function snap(o: SnapOptions): Promise<void> {
  let head = heads.get(o.head);
  if (!head) {
    head = await loadHead(`/public/heads/${o.head}.glb`);
    heads.set(o.head, head);
  }
  field.fill(0);
  if (o.expression) {
    const v = expressionVectors(o.expression, o.intensity ?? 1);
    FEATURES.forEach((f, i) => field.set(v[f], 3 * i));
  }
  applyFeatureDisplacements(head, field);
  applyIdle(head, {
    blink: o.blink ?? 0,
    eyeYaw: o.eyeYaw ?? 0,
    eyePitch: o.eyePitch ?? 0,
    headYaw: o.headYaw ?? 0,
    headPitch: 0,
    headRoll: 0,
  });
  fr.setHead(head);
  fr.setView(
    o.yaw !== undefined
      ? { distance: o.distance ?? 1, yaw: o.yaw }
      : { distance: o.distance ?? 1, view: o.view ?? 'frontal' },
  );
  fr.camera.position.y -= o.targetY ?? 0; // parallel shift: frame a lower part of the face
  fr.render();
}

/** Resizes the canvas and the drawing buffer to `size` × `size` CSS pixels. */
function snapSize(size: number): void {
  canvas.style.width = `${size}px`;
  canvas.style.height = `${size}px`;
  fr.setSize(size, size);
}

/**
 * Loses and restores the WebGL context (WEBGL_lose_context) and resolves once the renderer has
 * redrawn, with what it saw: whether it noticed the loss and whether it is drawing again.
 */
async function snapContextLoss(): Promise<{ sawLoss: boolean; restored: boolean }> {
  const gl = fr.renderer.getContext();
  const ext = gl.getExtension('WEBGL_lose_context');
  if (!ext) throw new Error('WEBGL_lose_context is not available');
  const lost = new Promise<void>((r) =>
    canvas.addEventListener('webglcontextlost', () => setTimeout(r, 0), { once: true }),
  );
  ext.loseContext();
  await lost;
  const sawLoss = fr.contextLost;
  const restored = new Promise<void>((r) =>
    canvas.addEventListener('webglcontextrestored', () => setTimeout(r, 0), { once: true }),
  );
  ext.restoreContext();
  await restored;
  fr.render();
  return { sawLoss, restored: !fr.contextLost };
}

(window as unknown as { snapContextLoss: typeof snapContextLoss }).snapContextLoss = snapContextLoss;
(window as unknown as { snapSize: typeof snapSize }).snapSize = snapSize;
(window as unknown as { snap: typeof snap }).snap = snap;
(window as unknown as { snapReady: boolean }).snapReady = true;

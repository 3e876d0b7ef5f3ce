/**
 * The life of one `<emoface-head>` on a page: connected and disconnected (size and visibility
 * observers, the prefers-reduced-motion query, its place on the shared stage), loading its head (the
 * `ready` promise, the status line, the `load` and `error` events), and failing visibly. It is the
 * element's {@link StageView}: the stage reads it every frame.
 */
import type { Deformation, HeadRig, LightPresetName, ViewSpec } from '../render/index.js';
import { asError } from './events.js';
import type { HeadShadow } from './shadow.js';
import { loadSharedHead, stage, type StageView } from './stage.js';

let reducedMotion: MediaQueryList | null = null;

/**
 * True when the user asked for reduced motion. Read from one page-wide media query, made when the first
 * element connects (false before that).
 */
export function prefersReducedMotion(): boolean {
  return reducedMotion?.matches ?? false;
}

/** What the lifecycle needs from its element. */
export interface LifecycleHost {
  /** The element: observed for size and visibility, and the target of `load` and `error`. */
  readonly element: HTMLElement;
  /** Its shadow DOM. */
  readonly shadow: HeadShadow;
  /** The URL of the head the attributes ask for. @throws for invalid attributes */
  headUrl(): string;
  /** How the head realises the field (`deformation` attribute). @throws for an invalid value */
  deformation(): Deformation;
  /** The camera now; called every frame, so it must not throw. */
  camera(): ViewSpec;
  /** The background CSS colour now. */
  background(): string;
  /** The light preset now; called every frame, so it must not throw. */
  light(): LightPresetName;
  /** Advances the face by `dt` seconds. */
  step(dt: number): void;
  /** Writes the face into `head`. */
  pose(head: HeadRig): void;
  /** Called when prefers-reduced-motion changes while connected. */
  onMotionPreference(): void;
}

/** Connection, loading and failure of one element; see the module comment. */
export class Lifecycle implements StageView {
  readonly #host: LifecycleHost;
  #head: HeadRig | null = null;
  #url = '';
  /** `<deformation> <url>` of the head shown or loading. */
  #key = '';
  #ready!: Promise<void>;
  #settle: { resolve: () => void; reject: (e: Error) => void } | null = null;
  #visible = true;
  #connected = false;
  #resize: ResizeObserver | null = null;
  #intersect: IntersectionObserver | null = null;

  constructor(host: LifecycleHost) {
    this.#host = host;
    this.#newReady();
  }

  /** True between connect and disconnect. */
  get connected(): boolean {
    return this.#connected;
  }

  /** The URL of the head being shown or loaded; empty before the first load. */
  get url(): string {
    return this.#url;
  }

  /** Resolves when the current head is loaded and shown; rejects when it cannot be. */
  get ready(): Promise<void> {
    return this.#ready;
  }

  // --- StageView ---

  /** The element's canvas. */
  get canvas(): HTMLCanvasElement {
    return this.#host.shadow.canvas;
  }

  /** False while the element is scrolled out of sight. */
  get visible(): boolean {
    return this.#visible;
  }

  /** The loaded head, or null while loading. */
  get head(): HeadRig | null {
    return this.#head;
  }

  /** The element's camera. */
  get view(): ViewSpec {
    return this.#host.camera();
  }

  /** The element's background colour. */
  get background(): string {
    return this.#host.background();
  }

  /** The element's light preset. */
  get light(): LightPresetName {
    return this.#host.light();
  }

  /** Advances the element's face. */
  step(dt: number): void {
    this.#host.step(dt);
  }

  /** Poses `head` as the element's face. */
  pose(head: HeadRig): void {
    this.#host.pose(head);
  }

  // --- lifecycle ---

  /**
   * On connect: watches the reduced-motion preference, size and visibility, sizes the canvas, loads the
   * head if none was asked for yet, and joins the stage.
   */
  connect(): void {
    this.#connected = true;
    reducedMotion ??=
      typeof matchMedia === 'function' ? matchMedia('(prefers-reduced-motion: reduce)') : null;
    reducedMotion?.addEventListener('change', this.#onMotionPreference);
    this.#resize = new ResizeObserver(() => this.#fit());
    this.#resize.observe(this.#host.element);
    this.#intersect = new IntersectionObserver((entries) => {
      for (const e of entries) this.#visible = e.isIntersecting;
    });
    this.#intersect.observe(this.#host.element);
    this.#fit();
    if (!this.#url) this.load();
    stage().add(this);
  }

  /** On disconnect: leaves the stage and stops watching. */
  disconnect(): void {
    this.#connected = false;
    stage().remove(this);
    this.#resize?.disconnect();
    this.#intersect?.disconnect();
    this.#resize = this.#intersect = null;
    reducedMotion?.removeEventListener('change', this.#onMotionPreference);
  }

  /**
   * Loads the head the attributes ask for (`head`, `heads-base`, `deformation`), unless it is the one
   * shown or loading. A new `ready` promise
   * starts once a head was shown; `load` fires when the head shows, `error` (through {@link fail}) when
   * it cannot. A load overtaken by a newer one is ignored.
   */
  load(): void {
    let url: string, deformation: Deformation;
    try {
      url = this.#host.headUrl();
      deformation = this.#host.deformation();
    } catch (e) {
      this.fail(asError(e));
      return;
    }
    const key = `${deformation} ${url}`;
    if (key === this.#key) return;
    this.#url = url;
    this.#key = key;
    if (this.#head || !this.#settle) this.#newReady();
    const status = this.#host.shadow.status;
    status.textContent = 'Loading head…';
    loadSharedHead(url, deformation).then(
      (head) => {
        if (key !== this.#key) return;
        this.#head = head;
        status.textContent = '';
        if (this.#connected) stage().draw();
        this.#settle?.resolve();
        this.#settle = null;
        this.#host.element.dispatchEvent(new CustomEvent('load', { detail: { url } }));
      },
      (e: unknown) => {
        if (key !== this.#key) return;
        this.fail(asError(e));
      },
    );
  }

  /** Shows `error` in the status line, rejects `ready`, logs it and fires `error`. */
  fail(error: Error): void {
    this.#host.shadow.status.textContent = error.message;
    this.#settle?.reject(error);
    this.#settle = null;
    console.error(error);
    this.#host.element.dispatchEvent(new CustomEvent('error', { detail: { error } }));
  }

  #newReady(): void {
    this.#ready = new Promise<void>((resolve, reject) => (this.#settle = { resolve, reject }));
    this.#ready.catch(() => {}); // reported through the error event; awaiting callers still see it
  }

  /** Sizes the canvas to the element in device pixels (redrawing at once when it changed). */
  #fit(): void {
    const r = this.#host.element.getBoundingClientRect();
    const dpr = typeof devicePixelRatio === 'number' ? devicePixelRatio : 1;
    const w = Math.max(1, Math.round(r.width * dpr));
    const h = Math.max(1, Math.round(r.height * dpr));
    const canvas = this.canvas;
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
      if (this.#head) stage().draw();
    }
  }

  readonly #onMotionPreference = (): void => this.#host.onMotionPreference();
}

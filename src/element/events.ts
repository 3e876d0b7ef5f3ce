/**
 * The events `<emoface-head>` dispatches, and how an engine event becomes one.
 */
import type { EmotionModelEvent } from '../engine/index.js';

/** `detail` of the `expressionstart` and `expressionend` events. */
export interface ExpressionEventDetail {
  /** Canonical expression id, e.g. `joy`. */
  readonly id: string;
  /** Target intensity of the event (a gain ≥ 0). */
  readonly intensity: number;
  /** The element's model time, seconds since it was connected. */
  readonly time: number;
}

/** Events dispatched by `<emoface-head>` (all bubble and cross shadow roots). */
export interface EmofaceHeadEventMap {
  /** An emotion event started: `trigger()`, a PAD impulse does not count. */
  expressionstart: CustomEvent<ExpressionEventDetail>;
  /** An emotion event's decay reached 0. */
  expressionend: CustomEvent<ExpressionEventDetail>;
  /** The head is loaded and shown. */
  load: CustomEvent<{ readonly url: string }>;
  /** The head could not be loaded, WebGL is missing, or an attribute value is invalid. */
  error: CustomEvent<{ readonly error: Error }>;
}

/** The `expressionstart` / `expressionend` event for a model event; it bubbles and is composed. */
export function expressionEvent(e: EmotionModelEvent): CustomEvent<ExpressionEventDetail> {
  const type = e.type === 'start' ? 'expressionstart' : 'expressionend';
  const detail: ExpressionEventDetail = { id: e.id, intensity: e.intensity, time: e.time };
  return new CustomEvent(type, { detail, bubbles: true, composed: true });
}

/** Any thrown value as an Error (non-errors are wrapped with their string form). */
export function asError(e: unknown): Error {
  return e instanceof Error ? e : new Error(String(e));
}

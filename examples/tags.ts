/**
 * Emotion tags in agent messages: `"Great to see you! [joy, 0.3]"`. Shared by the agent example; copy it
 * into your own agent front end.
 */

/** One `[label, intensity]` tag. */
export interface EmotionTag {
  readonly label: string;
  /** A gain ≥ 0; a tag without a number (`[joy]`) means 1. */
  readonly intensity: number;
}

const TAG = /\[\s*([A-Za-z][\w-]*)\s*(?:,\s*(\d+(?:\.\d+)?|\.\d+)\s*)?\]/g;

/** Splits a message into its text (tags removed, spaces tidied) and its tags, in order. */
export function parseTags(message: string): { text: string; tags: EmotionTag[] } {
  const tags: EmotionTag[] = [];
  const text = message
    .replace(TAG, (_, label: string, value?: string) => {
      tags.push({ label, intensity: value === undefined ? 1 : Number(value) });
      return ' ';
    })
    .replace(/\s+/g, ' ')
    .trim();
  return { text, tags };
}

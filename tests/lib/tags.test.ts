import { describe, expect, it } from 'vitest';
import { parseTags } from '../../examples/tags.js';

describe('emotion tags in agent messages (examples/tags.ts)', () => {
  it('splits text and tags, in order', () => {
    expect(parseTags('Great news! [joy, 0.8] Really [surprised,1.5].')).toEqual({
      text: 'Great news! Really .',
      tags: [
        { label: 'joy', intensity: 0.8 },
        { label: 'surprised', intensity: 1.5 },
      ],
    });
  });
  it('reads a tag without a number as 1 and leaves other brackets alone', () => {
    expect(parseTags('[sad] oh [see note 3]')).toEqual({
      text: 'oh [see note 3]',
      tags: [{ label: 'sad', intensity: 1 }],
    });
    expect(parseTags('no tags').tags).toEqual([]);
  });
});

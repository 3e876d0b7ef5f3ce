import { describe, expect, it } from 'vitest';
import { canonicalJson } from '../../src/study/canonical.js';

describe('canonicalJson', () => {
  it('sorts keys at every level and writes what JSON.stringify writes otherwise', () => {
    expect(canonicalJson({ b: 1, a: [{ d: 1, c: null }, undefined], e: undefined })).toBe(
      '{"a":[{"c":null,"d":1},null],"b":1}',
    );
    expect(canonicalJson({ t: new Date(0), n: NaN, s: 'é"' })).toBe(
      JSON.stringify({ n: null, s: 'é"', t: new Date(0) }),
    );
    expect(canonicalJson(undefined)).toBe('null');
  });

  it('keeps "__proto__" and "constructor" keys, so a changed value there is a different body', () => {
    const a = JSON.parse('{"r":{"joy":1,"__proto__":{"x":1},"constructor":2}}') as unknown;
    const b = JSON.parse('{"r":{"joy":1,"__proto__":{"x":2},"constructor":2}}') as unknown;
    expect(canonicalJson(a)).toBe('{"r":{"__proto__":{"x":1},"constructor":2,"joy":1}}');
    expect(canonicalJson(a)).not.toBe(canonicalJson(b));
  });
});

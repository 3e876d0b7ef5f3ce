import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { generateValidators } from '../../scripts/gen-validators.js';

describe('generated validators', () => {
  it('src/generated/validators.js is up to date with schemas/ (run npm run gen:validators)', () => {
    const current = readFileSync(new URL('../../src/generated/validators.js', import.meta.url), 'utf8');
    expect(current === generateValidators()).toBe(true);
  });
});

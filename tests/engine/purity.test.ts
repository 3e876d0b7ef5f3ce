import { ESLint } from 'eslint';
import { readdirSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';

const root = new URL('../..', import.meta.url).pathname;
const eslint = new ESLint({ cwd: root });
const lint = async (code: string) => {
  const [result] = await eslint.lintText(code, { filePath: `${root}src/engine/__probe__.ts` });
  return result!.messages.map((m) => m.message).join('\n');
};

describe('src/engine/ stays pure (lint rule)', { timeout: 60_000 }, () => {
  it.each([
    ["import * as THREE from 'three';\nexport const x = THREE;", /Only src\/render\/ imports three/],
    ['export const r = Math.random();', /seeded generator/],
    ['export const t = performance.now();', /pure/],
    ['export const t = Date.now();', /caller owns time/],
    ['export const d = new Date();', /caller owns time/],
    ['export const el = document.body;', /pure/],
    ['requestAnimationFrame(() => 0);', /pure/],
    ['setTimeout(() => 0, 1);', /pure/],
    ["import { readFileSync } from 'node:fs';\nexport const f = readFileSync;", /no Node I\/O/],
  ])('rejects %j', async (code, message) => {
    expect(await lint(code)).toMatch(message);
  });

  it('accepts plain math', async () => {
    expect(await lint('export const f = (t: number): number => Math.max(0, t);\n')).toBe('');
  });

  it('no engine file mentions a clock, the DOM or three', () => {
    const dir = `${root}src/engine/`;
    for (const file of readdirSync(dir).filter((f) => f.endsWith('.ts'))) {
      const text = readFileSync(dir + file, 'utf8');
      expect(text, file).not.toMatch(
        /from ['"]three|Math\.random\(|performance\.now|requestAnimationFrame\(|document\./,
      );
    }
  });
});

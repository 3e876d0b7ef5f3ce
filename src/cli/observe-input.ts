/**
 * The inputs of `npm run -s observe`: expands directories, sets aside missing files with a reason, and
 * reads what each image shows from a render manifest beside it (`manifest.json`, `<stem>.manifest.json`)
 * or else from its file name.
 */
import { existsSync, readFileSync, readdirSync, statSync } from 'node:fs';
import { basename, dirname, join, resolve } from 'node:path';
import { expressionFromFileName, stimulusExpression, type StimulusExpression } from './observe-labels.js';

/** An image to observe. */
export interface ObserveInput {
  /** The path as given (or joined from a given directory). */
  readonly file: string;
  /** Its absolute path. */
  readonly path: string;
  /** What it shows, when known. */
  readonly expression: StimulusExpression | null;
  /** Where `expression` came from. */
  readonly expressionFrom: 'manifest' | 'file name' | null;
}

/** A file that cannot be observed, with the reason (one line). */
export interface Skipped {
  readonly file: string;
  readonly reason: string;
}

/**
 * The expression of each image listed in the render manifests of a directory (`manifest.json` of a
 * batch, `*.manifest.json` of sequences), by base name; `expression: null` there is neutral. A manifest
 * that cannot be read is reported through `warn` and ignored.
 */
export function manifestExpressions(
  dir: string,
  warn: (line: string) => void,
): Map<string, StimulusExpression | null> {
  const out = new Map<string, StimulusExpression | null>();
  if (!existsSync(dir)) return out;
  for (const name of readdirSync(dir).sort()) {
    if (name !== 'manifest.json' && !name.endsWith('.manifest.json')) continue;
    const file = join(dir, name);
    let stimuli: unknown;
    try {
      stimuli = (JSON.parse(readFileSync(file, 'utf8')) as { stimuli?: unknown }).stimuli;
    } catch (err) {
      warn(`${file}: ignored, not valid JSON (${(err as Error).message})`);
      continue;
    }
    if (!Array.isArray(stimuli)) {
      warn(`${file}: ignored, it has no "stimuli" list (not a render manifest)`);
      continue;
    }
    for (const s of stimuli as { file?: unknown; expression?: unknown }[]) {
      if (typeof s?.file !== 'string') continue;
      const e = s.expression === null ? 'neutral' : typeof s.expression === 'string' ? s.expression : '';
      out.set(s.file, stimulusExpression(e));
    }
  }
  return out;
}

/** Expands and checks the given paths: files to observe, and those set aside with a reason. */
export function resolveInputs(
  paths: readonly string[],
  warn: (line: string) => void,
): { inputs: ObserveInput[]; skipped: Skipped[] } {
  const inputs: ObserveInput[] = [];
  const skipped: Skipped[] = [];
  const manifests = new Map<string, Map<string, StimulusExpression | null>>();
  const add = (file: string) => {
    const path = resolve(file);
    const dir = dirname(path);
    if (!manifests.has(dir)) manifests.set(dir, manifestExpressions(dir, warn));
    const listed = manifests.get(dir)!;
    if (listed.has(basename(path))) {
      const expression = listed.get(basename(path))!;
      inputs.push({ file, path, expression, expressionFrom: expression ? 'manifest' : null });
    } else {
      const expression = expressionFromFileName(path);
      inputs.push({ file, path, expression, expressionFrom: expression ? 'file name' : null });
    }
  };
  for (const p of paths) {
    if (!existsSync(p)) skipped.push({ file: p, reason: 'no such file' });
    else if (statSync(p).isDirectory()) {
      const pngs = readdirSync(p)
        .filter((f) => /\.png$/i.test(f))
        .sort();
      if (!pngs.length) skipped.push({ file: p, reason: 'a directory with no .png files' });
      for (const f of pngs) add(join(p, f));
    } else if (!statSync(p).isFile()) skipped.push({ file: p, reason: 'not a regular file' });
    else add(p);
  }
  return { inputs, skipped };
}

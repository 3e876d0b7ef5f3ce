/**
 * How every headless Chromium of the project is launched: the render command, the browser tests, the
 * benchmarks and scripts/snap-head.ts. The system Chromium (Debian's `chromium`), driven by playwright-core;
 * nothing is downloaded. WebGL runs on SwiftShader (no GPU).
 */
import { existsSync } from 'node:fs';
import type { LaunchOptions } from 'playwright-core';

/** The flags of every headless run: no GPU, no sandbox (root in CI), no background traffic or updates. */
export const CHROMIUM_ARGS: readonly string[] = Object.freeze([
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
]);

/** Where Chromium is expected: `$CHROMIUM_PATH`, else /usr/bin/chromium. Not checked. */
export function chromiumExecutable(): string {
  return process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
}

/**
 * The Chromium executable, checked to exist.
 * @param path - default {@link chromiumExecutable}()
 * @throws Error naming the path and the Debian package to install
 */
export function chromiumPath(path: string = chromiumExecutable()): string {
  if (!existsSync(path)) {
    throw new Error(
      `Chromium not found at ${path}: install the Debian package "chromium" (apt-get install chromium), or set CHROMIUM_PATH`,
    );
  }
  return path;
}

/**
 * Options for playwright-core's `chromium.launch`: the checked executable and {@link CHROMIUM_ARGS}.
 * @param o.executablePath - default {@link chromiumExecutable}()
 * @param o.args - flags added after {@link CHROMIUM_ARGS} (default none)
 */
export function chromiumLaunchOptions(
  o: { executablePath?: string; args?: readonly string[] } = {},
): LaunchOptions {
  return { executablePath: chromiumPath(o.executablePath), args: [...CHROMIUM_ARGS, ...(o.args ?? [])] };
}

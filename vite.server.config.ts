/**
 * Server build (`npm run build:server`): src/server/main.ts and everything it imports (our code,
 * fflate, ajv-formats' formats) in one ES module, dist-server/server/main.js, that plain `node` runs.
 * Only the server's run-time dependencies (deploy/package.json: better-sqlite3's native addon, pg)
 * stay imports, installed by `npm ci --omit=dev`. The bundle sits two directories below the root, as
 * src/server/ does, so the schemas/ the server reads at run time resolve the same from both.
 */
import { readFileSync } from 'node:fs';
import { builtinModules } from 'node:module';
import { resolve } from 'node:path';
import { defineConfig } from 'vite';

const root = import.meta.dirname;
/** The packages left to node_modules at run time: deploy/package.json's dependencies. */
export const SERVER_RUNTIME_DEPENDENCIES = Object.keys(
  (JSON.parse(readFileSync(resolve(root, 'deploy/package.json'), 'utf8')) as { dependencies: object })
    .dependencies,
);

export default defineConfig({
  publicDir: false,
  ssr: { noExternal: true, external: SERVER_RUNTIME_DEPENDENCIES, target: 'node' },
  build: {
    ssr: resolve(root, 'src/server/main.ts'),
    target: 'node20',
    outDir: 'dist-server',
    emptyOutDir: true,
    sourcemap: true,
    minify: false,
    rolldownOptions: {
      external: [
        ...builtinModules,
        /^node:/,
        ...SERVER_RUNTIME_DEPENDENCIES.map((d) => new RegExp(`^${d}($|/)`)),
      ],
      output: { entryFileNames: 'server/[name].js', chunkFileNames: 'server/[name]-[hash].js' },
    },
  },
});

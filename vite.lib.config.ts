/**
 * Library build (`npm run build:lib`): three ES module entry points in dist-lib/, three.js left to the
 * user (a peer dependency). Type declarations come from `tsc -p tsconfig.lib.json`. The app build
 * (vite.config.ts → dist/) is separate.
 */
import { resolve } from 'node:path';
import { defineConfig } from 'vite';

const src = (path: string) => resolve(import.meta.dirname, 'src', path);

export default defineConfig({
  publicDir: false, // the heads ship from public/heads (package.json "files"), not copied
  base: './', // asset URLs relative to the module (the KTX2 transcoder's worker), for the user's bundler
  // The KTX2 transcoder's worker (src/render/ktx2-worker.ts): an ES module importing the user's three,
  // with three's transcoder script inlined as text.
  worker: {
    format: 'es',
    rollupOptions: { external: (id: string) => /^three($|\/)/.test(id) && !id.endsWith('?raw') },
  },
  build: {
    target: 'es2022',
    outDir: 'dist-lib',
    emptyOutDir: true,
    sourcemap: true,
    minify: false,
    lib: {
      entry: {
        index: src('engine/index.ts'), // emoface: the engine, no three
        three: src('render/index.ts'), // emoface/three
        element: src('element/index.ts'), // emoface/element: registers <emoface-head>
        jspsych: src('jspsych/index.ts'), // emoface/jspsych: the emoface-trial plugin (jspsych a peer)
      },
      formats: ['es'],
      cssFileName: 'jspsych', // the only CSS: the jsPsych trial's (emoface/jspsych.css)
    },
    rollupOptions: {
      external: [/^three($|\/)/, /^jspsych($|\/)/],
      output: { chunkFileNames: 'chunks/[name]-[hash].js' },
    },
  },
});

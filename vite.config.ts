import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { defineConfig, type Plugin } from 'vite';

/**
 * three's Draco decoder (wasm and its wrapper) served and emitted at `decoders/draco/`, so compressed
 * avatars decode from the app's own files, never a CDN (src/render/decoders.ts).
 */
const DRACO_DIR = resolve(import.meta.dirname, 'node_modules/three/examples/jsm/libs/draco/gltf');
const DRACO_FILES = ['draco_wasm_wrapper.js', 'draco_decoder.wasm', 'draco_decoder.js'];
function decoders(): Plugin {
  return {
    name: 'emoface-decoders',
    configureServer(server) {
      server.middlewares.use((req, res, next) => {
        const m = /\/decoders\/draco\/([a-z_]+\.(?:js|wasm))$/.exec(req.url ?? '');
        if (!m || !DRACO_FILES.includes(m[1]!)) return next();
        res.setHeader('Content-Type', m[1]!.endsWith('.wasm') ? 'application/wasm' : 'text/javascript');
        res.end(readFileSync(resolve(DRACO_DIR, m[1]!)));
      });
    },
    generateBundle() {
      for (const f of DRACO_FILES)
        this.emitFile({
          type: 'asset',
          fileName: `decoders/draco/${f}`,
          source: readFileSync(resolve(DRACO_DIR, f)),
        });
    },
  };
}

const page = (name: string) => resolve(import.meta.dirname, name);

export default defineConfig({
  plugins: [decoders()],
  build: {
    target: 'es2022',
    outDir: 'dist',
    sourcemap: true,
    rollupOptions: {
      input: {
        index: page('index.html'),
        study: page('study.html'),
        render: page('render.html'),
        observe: page('observe.html'),
        rig: page('rig.html'),
        agent: page('examples/agent.html'),
        pad: page('examples/pad.html'),
        heads: page('examples/heads.html'),
      },
    },
  },
  server: { port: Number(process.env.PORT ?? 5173) },
  preview: { port: Number(process.env.PORT ?? 8080), strictPort: true },
});

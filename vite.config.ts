import { resolve } from 'node:path';
import { defineConfig } from 'vite';

const page = (name: string) => resolve(import.meta.dirname, name);

export default defineConfig({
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

// `npm start`: the results server. Plain JavaScript, so that plain node runs it in either install:
//  - a development install (`npm install`: tsx is there) runs the source, src/server/main.ts, under tsx;
//  - a production install (`npm ci --omit=dev` in a release, docs/server.md) runs the compiled server,
//    dist-server/server/main.js (`npm run build:server`), with no TypeScript tooling at all.
// Either way in this process, so signals (SIGTERM from systemd or Ctrl-C) reach the server directly.
import { existsSync } from 'node:fs';

const root = new URL('../', import.meta.url);
const source = new URL('src/server/main.ts', root);
const compiled = new URL('dist-server/server/main.js', root);

if (existsSync(new URL('node_modules/tsx/', root)) && existsSync(source)) {
  const { register } = await import('tsx/esm/api');
  register();
  await import(source.href);
} else if (existsSync(compiled)) {
  await import(compiled.href);
} else {
  console.error(
    'emoface: no server to start here: tsx is not installed (this is not a development install, `npm install`) ' +
      'and there is no compiled server, dist-server/server/main.js. A production install is a release: ' +
      '`npm run release` on a machine with the development install, then unpack it and `npm ci --omit=dev` ' +
      '(docs/server.md, "Production install").',
  );
  process.exit(1);
}

// Bundles the report viewer (src/viewer.js with three.js) into one classic script, for the rugosa binary to embed.
// Usage: node build.mjs OUT.js
import { build } from 'esbuild';

const out = process.argv[2];
if (!out) {
  console.error('usage: node build.mjs OUT.js');
  process.exit(2);
}
await build({
  entryPoints: [new URL('./src/viewer.js', import.meta.url).pathname],
  bundle: true,
  format: 'iife',
  minify: true,
  target: 'es2020',
  legalComments: 'eof',
  outfile: out,
  logLevel: 'warning',
});

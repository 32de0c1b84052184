// Bundles the viewer (three.js + src/) into one minified script, dist/viewer.js, that `oms replay --html` inlines
// into the report. Usage: node build.mjs [OUT_FILE] (default dist/viewer.js).
import {build} from 'esbuild';
import {readFileSync} from 'node:fs';
import {dirname, resolve} from 'node:path';
import {fileURLToPath} from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = resolve(process.argv[2] || resolve(here, 'dist/viewer.js'));
await build({
  entryPoints: [resolve(here, 'src/viewer.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['es2020'],
  outfile: out,
  legalComments: 'eof',
  logLevel: 'warning',
});
// the bundle is inlined in a <script> element: it must not close it
const text = readFileSync(out, 'utf8');
if (/<\/script/i.test(text)) {
  console.error(`build.mjs: ${out} contains "</script": it cannot be inlined`);
  process.exit(1);
}
console.log(`build.mjs: wrote ${out} (${text.length} bytes)`);

// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Bundles viewer/src/main.js (three.js and its controls included) into one minified IIFE,
// viewer/dist/viewer.js, which CMake embeds into the ikopt program (tools/view_page.cc).
// Deterministic: no timestamps, no source maps, a fixed target.
import * as esbuild from 'esbuild';
import { readFileSync, writeFileSync } from 'node:fs';

const out = new URL('./dist/viewer.js', import.meta.url).pathname;
await esbuild.build({
  entryPoints: [new URL('./src/main.js', import.meta.url).pathname],
  bundle: true,
  minify: true,
  format: 'iife',
  target: 'es2020',
  legalComments: 'none',
  outfile: out,
  logLevel: 'warning',
});
// The bundle goes inside <script>...</script> of a page: "</script" must not appear in it.
const text = readFileSync(out, 'utf8').replaceAll('</script', '<\\/script');
writeFileSync(out, text);
console.log(`viewer: wrote ${out} (${text.length} bytes)`);

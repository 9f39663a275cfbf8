// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Bundles viewer/src/main.js (three.js and its controls included) into one minified IIFE,
// viewer/dist/viewer.js, which CMake embeds into the ikopt program (tools/view_page.cc).
// Deterministic: no timestamps, no source maps, a fixed target.
import * as esbuild from 'esbuild';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname } from 'node:path';

const out = new URL('./dist/viewer.js', import.meta.url).pathname;
const result = await esbuild.build({
  entryPoints: [new URL('./src/main.js', import.meta.url).pathname],
  bundle: true,
  minify: true,
  format: 'iife',
  target: 'es2020',
  legalComments: 'eof',  // three.js's MIT licence notice stays in the bundle
  outfile: out,
  write: false,
  logLevel: 'warning',
});
// The bundle goes inside <script>...</script> of a page: "</script" must not appear in it.
const text = result.outputFiles[0].text.replaceAll('</script', '<\\/script');
// Rewritten only when it changed: CMake re-embeds the bundle when the file's time changes.
if (existsSync(out) && readFileSync(out, 'utf8') === text) {
  console.log(`viewer: ${out} is up to date (${text.length} bytes)`);
} else {
  mkdirSync(dirname(out), { recursive: true });
  writeFileSync(out, text);
  console.log(`viewer: wrote ${out} (${text.length} bytes)`);
}

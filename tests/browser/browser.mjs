// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Shared helpers of the browser tests (tests/browser/*_test.mjs): headless Debian Chromium
// driven by playwright-core (installed in viewer/node_modules by scripts/build-viewer), with
// SwiftShader so WebGL renders without a GPU. A test exits 77 (CTest SKIP_RETURN_CODE) with
// one line saying why when Chromium, playwright-core or the ikopt binary is missing.
import { createRequire } from 'node:module';
import { existsSync } from 'node:fs';
import path from 'node:path';

export const kSkip = 77;

export function skip(reason) {
  console.log(`SKIPPED: ${reason}`);
  process.exit(kSkip);
}

export function fail(message) {
  console.error(`FAILED: ${message}`);
  process.exit(1);
}

export function check(condition, message) {
  if (!condition) fail(message);
  console.log(`ok: ${message}`);
}

/// --name value pairs of argv.
export function args() {
  const out = {};
  const a = process.argv.slice(2);
  for (let i = 0; i < a.length; i += 2) out[a[i].replace(/^--/, '')] = a[i + 1];
  return out;
}

export const kChromium = process.env.IKOPT_CHROMIUM || '/usr/bin/chromium';

/// Launches Chromium; skips the test when it or playwright-core is absent.
export async function launch(viewerDir) {
  if (!existsSync(kChromium)) skip(`${kChromium} not found (scripts/setup-deps installs chromium)`);
  let playwright;
  try {
    playwright = createRequire(path.join(path.resolve(viewerDir), 'package.json'))('playwright-core');
  } catch (e) {
    skip(`playwright-core not installed in ${viewerDir}/node_modules (run scripts/build-viewer)`);
  }
  return playwright.chromium.launch({
    executablePath: kChromium,
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--ignore-gpu-blocklist'],
  });
}

/// Opens a URL in a fresh page of size w x h; returns {page, errors} where errors collects
/// console errors and uncaught exceptions.
export async function open(browser, url, w = 1000, h = 700) {
  const page = await browser.newPage({ viewport: { width: w, height: h } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.ikopt && window.ikopt.ready && window.ikopt.renders() > 0,
                             null, { timeout: 30000 });
  return { page, errors };
}

/// Waits until the page has drawn at least one more frame.
export async function settle(page) {
  const n = await page.evaluate(() => window.ikopt.renders());
  await page.evaluate(() => window.ikopt.viewer.requestRender());
  await page.waitForFunction((k) => window.ikopt.renders() > k, n, { timeout: 10000 });
}

/// Pixel statistics of a PNG screenshot (decoded in the page with a 2D canvas): the share of
/// pixels that differ from the background colour, the number of distinct colours (quantised),
/// and the centroid of the magenta pixels (window.ikopt.highlight) or null.
export async function pixelStats(page, png) {
  return page.evaluate(async (b64) => {
    const blob = await (await fetch(`data:image/png;base64,${b64}`)).blob();
    const bmp = await createImageBitmap(blob);
    const c = document.createElement('canvas');
    c.width = bmp.width;
    c.height = bmp.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(bmp, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const bg = [0xf4, 0xf5, 0xf7];
    let differ = 0, mx = 0, my = 0, mn = 0;
    const colours = new Set();
    for (let i = 0, p = 0; i < d.length; i += 4, ++p) {
      const r = d[i], g = d[i + 1], b = d[i + 2];
      if (Math.abs(r - bg[0]) + Math.abs(g - bg[1]) + Math.abs(b - bg[2]) > 30) differ += 1;
      colours.add((r >> 4) << 8 | (g >> 4) << 4 | (b >> 4));
      if (r > 200 && g < 70 && b > 200) {
        mx += p % c.width;
        my += Math.floor(p / c.width);
        mn += 1;
      }
    }
    return { width: c.width, height: c.height, differ: differ / (c.width * c.height),
             colours: colours.size, magenta: mn > 0 ? [mx / mn + 0.5, my / mn + 0.5, mn] : null };
  }, png.toString('base64'));
}

/// Screen position of the highlighted node compared with the projection of a model-world
/// point: returns the distance in pixels.
export async function highlightOffset(page, p_W) {
  await settle(page);
  const shot = await page.screenshot();
  const stats = await pixelStats(page, shot);
  if (!stats.magenta) return { distance: Infinity, stats };
  const [x, y] = await page.evaluate((p) => window.ikopt.project(p), p_W);
  const [mx, my] = stats.magenta;
  return { distance: Math.hypot(mx - x, my - y), stats, screen: [x, y], found: [mx, my] };
}

// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Browser test of `ikopt serve` (CTest browser.serve_drag):
//   node serve_test.mjs --ikopt BIN --viewer DIR --work DIR [--shot FILE.png] [--drags N]
// Starts `ikopt serve --goals data/goals/panda_reach.json --port 0` (the shared Panda of --models
// with its meshes, or the embedded one), opens
// the page, and drags the gizmo of the "reach" target with the mouse (press on the gizmo's
// centre handle, move, release). Then: the target moved, the page posted it and drew the answer
// (panda_link8, the goal's frame, is drawn at the new target within 1e-4 m), the server's answer
// converged with position and rotation errors within the goal file's tolerances (1e-5), and the
// same request sent again by this test gets the same answer. Then N more moves measure the
// solve-to-render round trip (request sent -> answer drawn), whose median is printed.
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { args, check, fail, launch, open, settle } from './browser.mjs';

const a = args();
mkdirSync(a.work, { recursive: true });
const drags = Number(a.drags || 30);

// The shared Panda (with its collision meshes) when present, else the embedded one.
const urdf = a.models ? path.join(a.models, 'panda/panda.urdf') : '';
const model = urdf && existsSync(urdf)
  ? ['--model', urdf, '--package-path', path.join(a.models, 'panda')] : [];
const server = spawn(a.ikopt, ['serve', ...model, '--goals', 'data/goals/panda_reach.json', '--port', '0'],
                     { stdio: ['ignore', 'pipe', 'pipe'] });
let serverOut = '';
server.stderr.on('data', (d) => { serverOut += d; });
const port = await new Promise((resolve, reject) => {
  const timer = setTimeout(() => reject(new Error(`no port from ikopt serve: ${serverOut}`)), 20000);
  server.stdout.on('data', (d) => {
    serverOut += d;
    const m = /listening on http:\/\/127\.0\.0\.1:(\d+)\//.exec(serverOut);
    if (m) { clearTimeout(timer); resolve(Number(m[1])); }
  });
  server.on('exit', (code) => reject(new Error(`ikopt serve exited ${code}: ${serverOut}`)));
}).catch((e) => fail(e.message));
const base = `http://127.0.0.1:${port}`;
console.log(`ikopt serve on ${base}`);

const median = (v) => { const s = [...v].sort((x, y) => x - y); return s[Math.floor((s.length - 1) / 2)]; };
let browser;
try {
  browser = await launch(a.viewer);
  const { page, errors } = await open(browser, base + '/', 1000, 700);
  const node = () => page.evaluate(() => {
    const f = window.ikopt.viewer.figures[0];
    const p = f.nodes[f.nodeIndex.get('panda_link8')].position;
    return [p.x, p.y, p.z];
  });
  const target = () => page.evaluate(() => {
    const p = window.ikopt.live().gizmos[0].handle.position;
    return [p.x, p.y, p.z];
  });
  const before = await target();
  const linkBefore = await node();
  check((await page.evaluate(() => window.ikopt.live().gizmos.length)) === 1, 'one gizmo (on "reach")');

  // The mouse drag: press on the gizmo's centre (free-move handle), move, release.
  await settle(page);
  const [x, y] = await page.evaluate((p) => window.ikopt.project(p), before);
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 10; ++k) await page.mouse.move(x + 6 * k, y + 3 * k);
  await page.mouse.up();
  const after = await target();
  const moved = Math.hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2]);
  check(moved > 0.02, `the drag moved the target by ${moved.toFixed(3)} m`);
  // Wait for the answer to the final target position.
  await page.waitForFunction((t) => {
    const live = window.ikopt.live();
    if (!live.last || live.inFlight || live.pending) return false;
    const p = live.last.request.targets.reach.position;
    return Math.hypot(p[0] - t[0], p[1] - t[1], p[2] - t[2]) < 1e-12;
  }, after, { timeout: 20000 });
  const last = await page.evaluate(() => window.ikopt.live().last);
  const reach = last.answer.errors.find((e) => e.name === 'reach');
  check(last.answer.status === 'converged', `the server's answer: ${last.answer.status} in ` +
        `${(last.answer.time_s * 1e3).toFixed(2)} ms`);
  check(reach.position_error < 1e-5 && reach.rotation_error < 1e-5,
        `reach errors ${reach.position_error.toExponential(2)} m, ${reach.rotation_error.toExponential(2)} rad (< 1e-5)`);
  await settle(page);
  const linkAfter = await node();
  const off = Math.hypot(linkAfter[0] - after[0], linkAfter[1] - after[1], linkAfter[2] - after[2]);
  check(off < 1e-4, `panda_link8 drawn ${off.toExponential(2)} m from the dragged target`);
  const linkMoved = Math.hypot(linkAfter[0] - linkBefore[0], linkAfter[1] - linkBefore[1], linkAfter[2] - linkBefore[2]);
  check(linkMoved > 0.02, `the robot followed (panda_link8 moved ${linkMoved.toFixed(3)} m)`);
  const status = await page.locator('#status').textContent();
  check(/^solve: converged, [0-9.]+ ms/.test(status), `the page shows "${status}"`);
  // The same request from outside the page: the same answer.
  const again = await (await fetch(base + '/solve', { method: 'POST', body: JSON.stringify(last.request) })).json();
  const dq = Math.max(...Object.keys(again.q).map((k) => Math.abs(again.q[k] - last.answer.q[k])));
  check(again.status === 'converged' && dq < 1e-9, `the server answers the same request alike (|dq| ${dq.toExponential(1)})`);
  // GET /model: the scene the page draws.
  const scene = await (await fetch(base + '/model')).json();
  check(scene.format === 'ikopt-scene' && scene.live.solve === '/solve' &&
        scene.markers.some((m) => m.name === 'reach' && m.draggable), 'GET /model: the scene with a draggable "reach"');
  // An unreachable target: answered within the budgets (best effort), not hung.
  const t1 = Date.now();
  const far = await fetch(base + '/solve', { method: 'POST', body: JSON.stringify({ targets: { reach: [3, 3, 3] } }) });
  const farAnswer = await far.json();
  check(far.status === 200 && farAnswer.status !== 'converged' && Date.now() - t1 < 3000,
        `an unreachable target: ${farAnswer.status} in ${Date.now() - t1} ms (${farAnswer.message})`);
  if (a.shot) {
    writeFileSync(a.shot, await page.screenshot());
    console.log(`wrote ${a.shot}`);
  }

  // Round trips: N moves of the target (programmatic, as a drag does), each answered and drawn.
  const trips = [];
  const solves = [];
  for (let k = 0; k < drags; ++k) {
    const n = await page.evaluate(() => window.ikopt.live().answers);
    await page.evaluate((k) => {
      const live = window.ikopt.live();
      const h = live.gizmos[0].handle;
      h.position.x += 0.01 * Math.cos(k / 3);
      h.position.z += 0.01 * Math.sin(k / 3);
      live.request();
    }, k);
    await page.waitForFunction((m) => window.ikopt.live().answers > m, n, { timeout: 10000 });
    const l = await page.evaluate(() => window.ikopt.live().last);
    if (l.answer.status !== 'converged') fail(`move ${k}: ${l.answer.status}`);
    trips.push(l.round_trip_ms);
    solves.push(l.answer.time_s * 1e3);
  }
  console.log(`round trip (request -> answer drawn) over ${drags} moves: median ` +
              `${median(trips).toFixed(2)} ms, max ${Math.max(...trips).toFixed(2)} ms; ` +
              `solve time median ${median(solves).toFixed(3)} ms`);
  check(errors.length === 0, `no console error (${errors.length}: ${errors.join(' | ')})`);
  console.log('PASSED');
} finally {
  if (browser) await browser.close();
  server.kill('SIGTERM');
}

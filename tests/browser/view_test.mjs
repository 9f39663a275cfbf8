// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Browser test of `ikopt view` pages (CTest browser.view_*; tests/viewer_tests.cmake):
//   node view_test.mjs --case panda|clip|motion|retarget --ikopt BIN --models DIR --viewer DIR
//                      --work DIR [--shot FILE.png]
// panda:  a Panda solve (`ikopt solve --out`) with its goal file;
// clip:   the 131_01 whole-figure edit (`ikopt animate --out`), source grey and edit coloured;
// motion: a robot motion CSV on the Unitree H1 that this test writes (root moving and turning,
//         legs and arms swinging), or the one given with --csv FILE [--urdf FILE] [--root LINK]
//         (e.g. an `ikopt retarget --out` result; the scrub check uses frame 3/4 of the clip and
//         the CSV's own root positions);
// retarget: `ikopt retarget --out` of 131_01 on the H1 (data/retarget/h1_cmu.json), as motion.
// Each page is opened headless from a file:// URL (so no network) and must load with no console
// error and a canvas that is not blank (pixel statistics of a screenshot). For a motion, the
// test scrubs the timeline to frame k with the slider and checks that a highlighted node is
// drawn where the projection of its position at frame k falls (within 3 px) — for the H1 the
// expected position is the root position the test itself wrote into the CSV.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { args, check, fail, highlightOffset, launch, open, pixelStats, settle, skip } from './browser.mjs';

const a = args();
const work = a.work;
mkdirSync(work, { recursive: true });
const ikopt = (...argv) => execFileSync(a.ikopt, argv, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });

function need(file) {
  if (!existsSync(file)) skip(`models not found: ${file} (set IKOPT_MODELS_DIR)`);
  return file;
}

// The H1 motion: 60 frames at 30 Hz, root walking forward 1 m and turning by 60 degrees.
function writeH1Motion(file) {
  const joints = ['left_hip_pitch_joint', 'left_knee_joint', 'right_hip_pitch_joint',
                  'right_knee_joint', 'left_shoulder_pitch_joint', 'right_shoulder_pitch_joint',
                  'left_elbow_joint', 'right_elbow_joint'];
  const rows = [['frame', 'time', 'root_x', 'root_y', 'root_z', 'root_qx', 'root_qy', 'root_qz',
                 'root_qw', ...joints].join(',')];
  const roots = [];
  for (let k = 0; k < 60; ++k) {
    const s = k / 59, phase = 2 * Math.PI * k / 30;
    const yaw = (Math.PI / 3) * s;
    const root = [1.0 * s, 0.3 * s, 1.0 + 0.02 * Math.sin(2 * phase)];
    roots.push(root);
    const swing = 0.5 * Math.sin(phase);
    const q = [-0.3 + swing, 0.6 + 0.3 * Math.sin(phase + 1), -0.3 - swing,
               0.6 + 0.3 * Math.sin(phase + 1 + Math.PI), -swing, swing, 0.8, 0.8];
    rows.push([k, (k / 30).toFixed(6), ...root.map((v) => v.toFixed(6)), 0, 0,
               Math.sin(yaw / 2).toFixed(9), Math.cos(yaw / 2).toFixed(9),
               ...q.map((v) => v.toFixed(6))].join(','));
  }
  writeFileSync(file, rows.join('\n') + '\n');
  return roots;
}

// The root positions (root_x, root_y, root_z) of every row of a motion CSV.
function readRoots(file) {
  const lines = readFileSync(file, 'utf8').trim().split('\n');
  const h = lines[0].split(',');
  const c = ['root_x', 'root_y', 'root_z'].map((n) => h.indexOf(n));
  return lines.slice(1).map((l) => { const v = l.split(','); return c.map((i) => Number(v[i])); });
}

const models = a.models;
let page_file, scrub = null;
switch (a.case) {
  case 'panda': {
    const urdf = need(path.join(models, 'panda/panda.urdf'));
    const pose = path.join(work, 'panda_reach.pose.json');
    ikopt('solve', '--goals', 'data/goals/panda_reach.json', '--out', pose);
    page_file = path.join(work, 'panda_reach.html');
    ikopt('view', '--model', urdf, '--package-path', path.join(models, 'panda'), '--goals',
          'data/goals/panda_reach.json', '--pose', pose, '--out', page_file);
    break;
  }
  case 'clip': {
    const bvh = need(path.join(models, 'bvh_cmu/131_01.bvh'));
    const spec = 'examples/character/131_01_whole_figure.json';
    const edited = path.join(work, '131_01_whole_figure.bvh');
    ikopt('animate', '--bvh', bvh, '--goals', spec, '--limits', 'data/limits/cmu_limits.json',
          '--out', edited);
    page_file = path.join(work, '131_01_whole_figure.html');
    ikopt('view', '--bvh', bvh, '--edited', edited, '--goals', spec, '--out', page_file);
    scrub = { figure: 'edited', node: 'RightWrist', frame: 900, expected: null };
    break;
  }
  case 'retarget': {
    // `ikopt retarget` of 131_01 onto the H1 (data/retarget/h1_cmu.json), then as a motion.
    const bvh = need(path.join(models, 'bvh_cmu/131_01.bvh'));
    a.urdf = need(path.join(models, 'unitree_h1/h1.urdf'));
    a.csv = path.join(work, 'h1_retarget_131_01.csv');
    ikopt('retarget', '--bvh', bvh, '--model', a.urdf, '--map', 'data/retarget/h1_cmu.json',
          '--out', a.csv);
  }
  // falls through
  case 'motion': {
    // --csv FILE (e.g. `ikopt retarget --out`) instead of the written motion; --urdf, --root.
    const urdf = need(a.urdf || path.join(models, 'unitree_h1/h1.urdf'));
    const csv = a.csv || path.join(work, 'h1_motion.csv');
    const roots = a.csv ? readRoots(need(a.csv)) : writeH1Motion(csv);
    const k = a.csv ? Math.floor(0.75 * (roots.length - 1)) : 45;
    page_file = path.join(work, path.basename(csv, '.csv') + '.html');
    ikopt('view', '--model', urdf, '--motion', csv, '--out', page_file);
    scrub = { figure: 'robot', node: a.root || 'pelvis', frame: k, expected: roots[k], first: roots[0] };
    break;
  }
  default:
    fail(`unknown --case ${a.case}`);
}

const browser = await launch(a.viewer);
try {
  const t0 = Date.now();
  const { page, errors } = await open(browser, 'file://' + path.resolve(page_file));
  console.log(`loaded ${page_file} in ${Date.now() - t0} ms`);
  await settle(page);
  const shot = await page.screenshot();
  const stats = await pixelStats(page, shot);
  console.log(`screenshot: ${stats.width}x${stats.height}, ${(100 * stats.differ).toFixed(1)} % ` +
              `non-background pixels, ${stats.colours} colours`);
  check(stats.differ > 0.03 && stats.colours > 30, 'the canvas is not blank');
  // Frame axes on demand: toggling them changes the picture.
  await page.locator('#show-axes').check();
  await settle(page);
  const withAxes = await pixelStats(page, await page.screenshot());
  check(withAxes.colours !== stats.colours || Math.abs(withAxes.differ - stats.differ) > 1e-4,
        'the frame-axes toggle draws axes');
  await page.locator('#show-axes').uncheck();
  if (scrub) {
    const n = await page.evaluate(() => window.ikopt.numFrames);
    check(n > scrub.frame, `the timeline has ${n} frames`);
    await page.evaluate(({ f, node }) => window.ikopt.highlight(f, node), { f: scrub.figure, node: scrub.node });
    const expected0 = scrub.first || await page.evaluate(({ f, node }) => window.ikopt.nodePosition(f, node, 0),
                                                         { f: scrub.figure, node: scrub.node });
    const at0 = await highlightOffset(page, expected0);
    check(at0.distance < 3, `frame 0: ${scrub.node} drawn ${at0.distance.toFixed(2)} px from its projection`);
    await page.locator('#scrub').fill(String(scrub.frame));
    const shown = await page.evaluate(() => window.ikopt.frame());
    check(shown === scrub.frame, `the slider moved the timeline to frame ${shown}`);
    const label = await page.locator('#frame-label').textContent();
    check(label.startsWith(`frame ${scrub.frame} `), `the frame label says "${label.trim()}"`);
    const expected = scrub.expected || await page.evaluate(({ f, node, k }) => window.ikopt.nodePosition(f, node, k),
                                                           { f: scrub.figure, node: scrub.node, k: scrub.frame });
    const atK = await highlightOffset(page, expected);
    check(atK.distance < 3, `frame ${scrub.frame}: ${scrub.node} drawn at ` +
          `(${atK.found.map((v) => v.toFixed(1))}) px, ${atK.distance.toFixed(2)} px from the projection of its position`);
    const moved = Math.hypot(atK.found[0] - at0.found[0], atK.found[1] - at0.found[1]);
    check(moved > 30, `the node moved ${moved.toFixed(0)} px on screen between frame 0 and ${scrub.frame}`);
    await page.evaluate(() => window.ikopt.viewer.scene.traverse((o) => {
      if (o.material && o.material.color && o.material.color.getHex() === 0xff00ff) o.visible = false;
    }));
  }
  if (a.shot) {
    await settle(page);
    writeFileSync(a.shot, await page.screenshot());
    console.log(`wrote ${a.shot}`);
  }
  check(errors.length === 0, `no console error (${errors.length}: ${errors.join(' | ')})`);
  console.log('PASSED');
} finally {
  await browser.close();
}

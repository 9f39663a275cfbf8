// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Entry point of the page `ikopt view` writes and `ikopt serve` serves: reads the scene JSON
// embedded in <script id="ikopt-scene">, draws it (figures, grid floor, goal markers, frame
// axes on demand) with orbit/pan/zoom, a timeline for motions, and the live gizmos when the
// scene names a solve endpoint. window.ikopt exposes the state the browser tests check.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { Figure } from './figure.js';
import { Markers } from './markers.js';
import { Timeline } from './timeline.js';
import { LiveSession } from './live.js';

const kStyle = `
html, body { margin: 0; height: 100%; overflow: hidden; font: 13px system-ui, sans-serif; }
#view { position: absolute; inset: 0; }
#panel { position: absolute; left: 8px; top: 8px; background: rgba(255,255,255,0.85);
  padding: 6px 10px; border-radius: 4px; max-width: 45%; }
#panel h1 { font-size: 14px; margin: 0 0 4px 0; }
#panel label { margin-right: 10px; white-space: nowrap; }
#status { color: #333; margin-top: 4px; font-variant-numeric: tabular-nums; }
#timeline { position: absolute; left: 8px; right: 8px; bottom: 8px; display: flex; gap: 8px;
  align-items: center; background: rgba(255,255,255,0.85); padding: 4px 8px; border-radius: 4px; }
#scrub { flex: 1; }
#frame-label { font-variant-numeric: tabular-nums; min-width: 190px; }
`;

class Viewer {
  constructor(scene) {
    this.data = scene;
    const style = document.createElement('style');
    style.textContent = kStyle;
    document.head.append(style);
    this.container = document.createElement('div');
    this.container.id = 'view';
    document.body.append(this.container);

    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setSize(window.innerWidth, window.innerHeight);
    this.renderer.setClearColor(0xf4f5f7);
    this.container.append(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x606070, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, 6, 4);
    this.scene.add(sun);

    // The model's world frame: z up (URDF) or y up (BVH); three.js draws y up.
    this.world = new THREE.Group();
    this.world.name = 'world';
    if (scene.up === 'z') this.world.rotation.x = -Math.PI / 2;
    this.scene.add(this.world);
    this.scene.updateMatrixWorld(true);

    this.figures = scene.figures.map((f) => new Figure(f));
    for (const f of this.figures) this.world.add(f.group);
    this.numFrames = Math.max(1, ...this.figures.map((f) => f.numFrames));

    const box = this.bounds();
    const size = box.getSize(new THREE.Vector3());
    const extent = Math.max(size.x, size.y, size.z, 0.5);
    this.extent = extent;
    this.markers = new Markers(scene.markers, Math.max(extent / 1.5, 0.4));
    this.world.add(this.markers.group);

    // Grid floor on the ground plane (y = 0 after the up rotation), centred under the figure.
    const centre = box.getCenter(new THREE.Vector3());
    const gridSize = Math.ceil(Math.max(size.x, size.z, 1) * 2 + 1);
    this.grid = new THREE.GridHelper(gridSize, gridSize * 4, 0x8a8f99, 0xc9ccd2);
    this.grid.position.set(Math.round(centre.x), 0, Math.round(centre.z));
    this.scene.add(this.grid);
    this.worldAxes = new THREE.AxesHelper(0.3 * extent);
    this.world.add(this.worldAxes);

    this.camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.01, 200);
    const dir = new THREE.Vector3(1.0, 0.55, 1.3).normalize();
    this.camera.position.copy(centre).addScaledVector(dir, extent * 2.2);
    this.orbit = new OrbitControls(this.camera, this.renderer.domElement);
    this.orbit.target.copy(centre);
    this.orbit.update();
    this.orbit.addEventListener('change', () => this.requestRender());

    this.buildPanel();
    if (this.numFrames > 1) {
      this.timeline = new Timeline(document.body, this.numFrames, scene.frame_time, (t) => this.setFrame(t));
    }
    this.markers.setFrame(0);
    if (scene.live) this.live = new LiveSession(this, scene.live);

    window.addEventListener('resize', () => {
      this.camera.aspect = window.innerWidth / window.innerHeight;
      this.camera.updateProjectionMatrix();
      this.renderer.setSize(window.innerWidth, window.innerHeight);
      this.requestRender();
    });
    this.renders = 0;
    this.dirty = true;
    this.renderer.setAnimationLoop((now) => {
      if (this.timeline) this.timeline.tick(now);
      if (!this.dirty) return;
      this.dirty = false;
      this.renderer.render(this.scene, this.camera);
      this.renders += 1;
    });
  }

  /// Bounding box (three.js world) of every node over a sample of frames.
  bounds() {
    const box = new THREE.Box3();
    const m = this.world.matrixWorld;
    for (const f of this.figures) {
      const step = Math.max(1, Math.floor(f.numFrames / 50));
      for (let t = 0; t < f.numFrames; t += step) {
        for (let i = 0; i < f.numNodes; ++i) box.expandByPoint(f.nodePosition(i, t).applyMatrix4(m));
      }
    }
    box.expandByPoint(new THREE.Vector3(box.min.x, 0, box.min.z));
    return box;
  }

  buildPanel() {
    const panel = document.createElement('div');
    panel.id = 'panel';
    const h = document.createElement('h1');
    h.textContent = this.data.title || 'ikopt';
    panel.append(h);
    const toggle = (id, text, on, apply) => {
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.id = id;
      box.checked = on;
      box.addEventListener('change', () => { apply(box.checked); this.requestRender(); });
      label.append(box, ' ' + text);
      panel.append(label);
      apply(on);
    };
    toggle('show-axes', 'frame axes', false, (v) => this.figures.forEach((f) => f.setAxesVisible(v)));
    toggle('show-markers', 'goals', true, (v) => { this.markers.group.visible = v; });
    if (this.figures.length > 1) {
      for (const f of this.figures) {
        toggle('show-' + f.name, f.spec.label || f.name, true, (v) => { f.group.visible = v; });
      }
    }
    this.status = document.createElement('div');
    this.status.id = 'status';
    this.status.textContent = this.data.subtitle || '';
    panel.append(this.status);
    document.body.append(panel);
  }

  setStatus(text) { this.status.textContent = text; }
  requestRender() { this.dirty = true; }

  setFrame(t) {
    for (const f of this.figures) f.setFrame(t);
    this.markers.setFrame(t);
    this.frame = t;
    this.requestRender();
  }

  /// Screen position (CSS pixels from the top left) of a point given in the model world frame.
  project(p) {
    this.scene.updateMatrixWorld(true);
    const v = new THREE.Vector3(p[0], p[1], p[2]).applyMatrix4(this.world.matrixWorld);
    v.project(this.camera);
    const r = this.renderer.domElement.getBoundingClientRect();
    return [r.left + (v.x + 1) / 2 * r.width, r.top + (1 - v.y) / 2 * r.height];
  }
}

function start() {
  const el = document.getElementById('ikopt-scene');
  if (!el) throw new Error('ikopt viewer: the page has no scene (script#ikopt-scene)');
  const viewer = new Viewer(JSON.parse(el.textContent));
  // What the browser tests read (tests/browser/): the viewer, and when it has drawn.
  window.ikopt = {
    viewer,
    ready: true,
    renders: () => viewer.renders,
    frame: () => (viewer.timeline ? viewer.timeline.frame : 0),
    numFrames: viewer.numFrames,
    project: (p) => viewer.project(p),
    nodePosition: (figure, node, t) => {
      const f = viewer.figures.find((x) => x.name === figure);
      const v = f.nodePosition(f.nodeIndex.get(node), t);
      return [v.x, v.y, v.z];
    },
    live: () => viewer.live,
    // A magenta ball drawn over everything at a node's origin (the tests find it on screenshots).
    highlight: (figure, node) => {
      const f = viewer.figures.find((x) => x.name === figure);
      const ball = new THREE.Mesh(new THREE.SphereGeometry(viewer.extent * 0.012, 16, 12),
                                  new THREE.MeshBasicMaterial({ color: 0xff00ff, depthTest: false }));
      ball.renderOrder = 999;
      f.nodes[f.nodeIndex.get(node)].add(ball);
      viewer.requestRender();
    },
  };
}

start();

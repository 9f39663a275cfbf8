// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Live mode (`ikopt serve`): a transform gizmo on each draggable goal target; moving one posts
// the targets to POST /solve (one request in flight, the latest targets win) and applies the
// answer's node poses to the robot, with the solve time shown.
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';

export class LiveSession {
  constructor(viewer, api) {
    this.viewer = viewer;
    this.api = api;  // { solve: "/solve" }
    this.inFlight = false;
    this.pending = false;
    this.seed = null;  // joints by name from the last answer (warm start)
    this.answers = 0;
    this.last = null;
    this.gizmos = [];
    for (const [name, handle] of viewer.markers.targets) {
      const spec = viewer.markers.items.find((i) => i.spec.name === name).spec;
      if (!spec.draggable) continue;
      const g = new TransformControls(viewer.camera, viewer.renderer.domElement);
      g.setSize(0.8);
      g.attach(handle);
      g.addEventListener('dragging-changed', (e) => { viewer.orbit.enabled = !e.value; });
      g.addEventListener('objectChange', () => this.request());
      g.addEventListener('change', () => viewer.requestRender());
      viewer.scene.add(g.getHelper());
      this.gizmos.push({ name, gizmo: g, handle, spec });
    }
  }

  /// The current targets of the draggable goals, in the model world frame.
  targets() {
    const out = {};
    for (const { name, handle, spec } of this.gizmos) {
      const p = handle.position;
      const t = { position: [p.x, p.y, p.z] };
      if (spec.quaternion) {
        const q = handle.quaternion;
        t.quaternion_xyzw = [q.x, q.y, q.z, q.w];
      }
      out[name] = t;
    }
    return out;
  }

  request() {
    if (this.inFlight) { this.pending = true; return; }
    this.send();
  }

  async send() {
    this.inFlight = true;
    this.pending = false;
    const started = performance.now();
    const body = { targets: this.targets() };
    if (this.seed) body.seed = this.seed;
    try {
      const r = await fetch(this.api.solve, {
        method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
      });
      const answer = await r.json();
      if (!r.ok) throw new Error(answer.error || `HTTP ${r.status}`);
      this.viewer.figures[0].applyPoses(answer.poses);
      this.seed = { joints: answer.q };
      this.viewer.requestRender();
      await new Promise((resolve) => requestAnimationFrame(() => resolve()));
      const roundTrip = performance.now() - started;
      this.answers += 1;
      this.last = { request: body, answer, round_trip_ms: roundTrip };
      this.viewer.setStatus(`solve: ${answer.status}, ${(answer.time_s * 1e3).toFixed(2)} ms ` +
                            `(round trip ${roundTrip.toFixed(1)} ms)`);
    } catch (e) {
      this.viewer.setStatus(`solve failed: ${e.message}`);
    } finally {
      this.inFlight = false;
      if (this.pending) this.send();
    }
  }
}

// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Goal markers, in the model's world frame: targets (a ball, with axes when the goal has an
// orientation), lines, planes, support polygons (one per frame for a motion) and obstacles.
// A marker with "frames": [first, last] shows only within that window of a motion.
import * as THREE from 'three';
import { shapeMesh } from './figure.js';

function vec(a) { return new THREE.Vector3(a[0], a[1], a[2]); }

function lineLoop(points, color, closed) {
  const g = new THREE.BufferGeometry().setFromPoints(points.map(vec));
  const m = new THREE.LineBasicMaterial({ color });
  return closed ? new THREE.LineLoop(g, m) : new THREE.Line(g, m);
}

export class Markers {
  constructor(specs, scale) {
    this.group = new THREE.Group();
    this.group.name = 'markers';
    this.items = [];
    this.targets = new Map();  // name -> Object3D (the draggable handle of `ikopt serve`)
    for (const spec of specs || []) {
      const obj = this.build(spec, scale);
      if (!obj) continue;
      obj.name = spec.name || spec.type;
      this.group.add(obj);
      this.items.push({ spec, obj });
    }
  }

  build(spec, scale) {
    const color = new THREE.Color(spec.color || '#d62728');
    switch (spec.type) {
      case 'target': {
        const g = new THREE.Group();
        g.position.copy(vec(spec.position));
        if (spec.quaternion) g.quaternion.set(...spec.quaternion);
        const ball = new THREE.Mesh(new THREE.SphereGeometry(0.025 * scale, 20, 14),
                                    new THREE.MeshStandardMaterial({ color, roughness: 0.4 }));
        g.add(ball);
        if (spec.quaternion) g.add(new THREE.AxesHelper(0.12 * scale));
        this.targets.set(spec.name, g);
        return g;
      }
      case 'line':
        return lineLoop(spec.points, color, false);
      case 'polygon': {
        if (!spec.per_frame) return lineLoop(spec.points, color, true);
        const g = new THREE.Group();
        g.userData.perFrame = spec.per_frame.map((pts) => {
          if (!pts || pts.length < 2) return null;
          const l = lineLoop(pts, color, true);
          l.visible = false;
          g.add(l);
          return l;
        });
        return g;
      }
      case 'plane': {
        const n = vec(spec.normal).normalize();
        const size = spec.size || 1.0 * scale;
        const m = new THREE.Mesh(new THREE.PlaneGeometry(size, size),
                                 new THREE.MeshBasicMaterial({ color, transparent: true, opacity: 0.2,
                                                               side: THREE.DoubleSide, depthWrite: false }));
        m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), n);
        m.position.copy(spec.point ? vec(spec.point) : n.clone().multiplyScalar(spec.offset || 0));
        return m;
      }
      case 'obstacle': {
        if (spec.shape.type === 'half_space') {
          return this.build({ type: 'plane', normal: spec.shape.normal, point: spec.shape.point,
                              color: spec.color || '#8c564b', size: 2 * scale }, scale);
        }
        const mat = new THREE.MeshStandardMaterial({ color: new THREE.Color(spec.color || '#8c564b'),
                                                     transparent: true, opacity: 0.6 });
        return shapeMesh(spec.shape, mat);
      }
      default:
        return null;
    }
  }

  /// Shows what belongs to frame t (windows, per-frame polygons).
  setFrame(t) {
    for (const { spec, obj } of this.items) {
      const inWindow = !spec.frames || (t >= spec.frames[0] && (spec.frames[1] === null || t <= spec.frames[1]));
      obj.visible = inWindow;
      if (obj.userData.perFrame) {
        obj.userData.perFrame.forEach((l, k) => { if (l) l.visible = k === t; });
      }
    }
  }
}

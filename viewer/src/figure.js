// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// One figure of the scene (a robot or a skeleton): a three.js Group per node (every frame of
// the model: links and user frames such as BVH end sites) placed by the poses the C++ side
// computed (forward kinematics is never done here), the node's shapes (URDF primitives,
// meshes) as children, and a capsule per bone between two node origins.
import * as THREE from 'three';
import { float32s, uint32s } from './data.js';

const kNodeStride = 7;  // px py pz qx qy qz qw per node and frame

export function shapeMesh(shape, material) {
  let geometry = null;
  switch (shape.type) {
    case 'sphere':
      geometry = new THREE.SphereGeometry(shape.radius, 24, 16);
      break;
    case 'box':
      geometry = new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
      break;
    case 'cylinder':
      geometry = new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 24);
      geometry.rotateX(Math.PI / 2);  // three's cylinders run along y, URDF's along z
      break;
    case 'capsule':
      geometry = new THREE.CapsuleGeometry(shape.radius, shape.length, 8, 16);
      geometry.rotateX(Math.PI / 2);
      break;
    case 'mesh': {
      geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(float32s(shape.vertices), 3));
      geometry.setIndex(new THREE.BufferAttribute(uint32s(shape.indices), 1));
      geometry.computeVertexNormals();
      break;
    }
    default:
      return null;
  }
  const mesh = new THREE.Mesh(geometry, material);
  const [x, y, z, qx, qy, qz, qw] = shape.pose;
  mesh.position.set(x, y, z);
  mesh.quaternion.set(qx, qy, qz, qw);
  return mesh;
}

export class Figure {
  constructor(spec) {
    this.spec = spec;
    this.name = spec.name;
    this.group = new THREE.Group();
    this.group.name = spec.name;
    this.poses = float32s(spec.poses);
    this.numNodes = spec.nodes.length;
    this.numFrames = this.poses.length / (kNodeStride * this.numNodes);
    const ghost = spec.style === 'ghost';
    const color = new THREE.Color(spec.color);
    const opacity = ghost ? 0.45 : 1.0;
    this.shapeMaterial = new THREE.MeshStandardMaterial({
      color: new THREE.Color(spec.shape_color || spec.color), roughness: 0.6, metalness: 0.1,
      transparent: ghost, opacity, depthWrite: !ghost,
    });
    this.boneMaterial = new THREE.MeshStandardMaterial({
      color, roughness: 0.5, metalness: 0.05, transparent: ghost, opacity, depthWrite: !ghost,
    });
    this.nodes = spec.nodes.map((node) => {
      const g = new THREE.Group();
      g.name = node.name;
      for (const shape of node.shapes || []) {
        const m = shapeMesh(shape, this.shapeMaterial);
        if (m) g.add(m);
      }
      this.group.add(g);
      return g;
    });
    this.nodeIndex = new Map(spec.nodes.map((n, i) => [n.name, i]));
    // Bones: a unit cylinder along y, scaled and oriented between two node origins per frame,
    // and a ball on every node a bone touches (together: capsules).
    const r = spec.bone_radius;
    this.boneGeometry = new THREE.CylinderGeometry(1, 1, 1, 12);
    const ball = new THREE.SphereGeometry(r * 1.25, 16, 12);
    const jointed = new Set();
    for (const [a, b] of spec.bones || []) { jointed.add(a); jointed.add(b); }
    for (const i of jointed) this.nodes[i].add(new THREE.Mesh(ball, this.boneMaterial));
    this.bones = (spec.bones || []).map(([a, b]) => {
      const m = new THREE.Mesh(this.boneGeometry, this.boneMaterial);
      m.userData = { a, b, r };
      this.group.add(m);
      return m;
    });
    this.axes = this.nodes.map((g) => {
      const axes = new THREE.AxesHelper(spec.axes_length || 0.1);
      axes.visible = false;
      g.add(axes);
      return axes;
    });
    this.frame = -1;
    this.setFrame(0);
  }

  /// Position (model world frame, m) of node i at frame t, from the poses of the scene.
  nodePosition(i, t) {
    const o = (t * this.numNodes + i) * kNodeStride;
    return new THREE.Vector3(this.poses[o], this.poses[o + 1], this.poses[o + 2]);
  }

  /// Sets every node from the stored poses of frame t (clamped to the clip).
  setFrame(t) {
    const f = Math.max(0, Math.min(this.numFrames - 1, Math.round(t)));
    this.frame = f;
    this.applyPoses(this.poses.subarray(f * this.numNodes * kNodeStride,
                                        (f + 1) * this.numNodes * kNodeStride));
  }

  /// Sets every node from 7 numbers per node (what `POST /solve` answers in "poses").
  applyPoses(p) {
    for (let i = 0; i < this.numNodes; ++i) {
      const o = i * kNodeStride;
      this.nodes[i].position.set(p[o], p[o + 1], p[o + 2]);
      this.nodes[i].quaternion.set(p[o + 3], p[o + 4], p[o + 5], p[o + 6]);
    }
    const up = new THREE.Vector3(0, 1, 0);
    for (const bone of this.bones) {
      const { a, b, r } = bone.userData;
      const pa = this.nodes[a].position, pb = this.nodes[b].position;
      const d = new THREE.Vector3().subVectors(pb, pa);
      const len = d.length();
      bone.visible = len > 1e-6;
      if (!bone.visible) continue;
      bone.position.copy(pa).addScaledVector(d, 0.5);
      bone.quaternion.setFromUnitVectors(up, d.multiplyScalar(1 / len));
      bone.scale.set(r, len, r);
    }
  }

  setAxesVisible(v) {
    for (const a of this.axes) a.visible = v;
  }
}

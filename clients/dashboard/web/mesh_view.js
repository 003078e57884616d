// Deforming muscle surfaces in three.js, one or several in one scene (a lone muscle's panel has
// one; a limb's has each of its muscles, each a "part" by name): triangles from each topology,
// positions and contractile strain per vertex from each binary frame, coloured blue
// (shortening) through white to red (lengthening) over +-STRAIN_RANGE; orbit controls to turn
// the view. Other objects (a limb's hinge and forearm) can be added to the scene.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

// |contractile strain| at full colour: the paper's muscle reaches -0.04 near MVC.
export const STRAIN_RANGE = 0.04;

const kShort = new THREE.Color(0x3b6fd8), kZero = new THREE.Color(0xf2f2f2), kLong = new THREE.Color(0xd8453b);
const kTendon = new THREE.Color(0xd9cfb8);  // passive tissue: no contractile strain to show
const scratch = new THREE.Color();

export function strainColor(eps, out) {
  const t = Math.max(-1, Math.min(1, eps / STRAIN_RANGE));
  return t < 0 ? out.copy(kZero).lerp(kShort, -t) : out.copy(kZero).lerp(kLong, t);
}

let software = null;
export function isSoftwareRenderer() {
  if (software === null) {
    const gl = document.createElement('canvas').getContext('webgl2');
    const info = gl && gl.getExtension('WEBGL_debug_renderer_info');
    software = !!info && /swiftshader|llvmpipe|software/i.test(gl.getParameter(info.UNMASKED_RENDERER_WEBGL));
    gl?.getExtension('WEBGL_lose_context')?.loseContext();
  }
  return software;
}

export class MeshView {
  constructor(container) {
    this.container = container;
    // preserveDrawingBuffer: the browser test reads the canvas' pixels back. Multisampling
    // only on a GPU: on a software renderer (SwiftShader, no GPU) it cost 15% of the frame
    // rate and 6 ms of delay (1400x900 page, 2 cores).
    this.renderer = new THREE.WebGLRenderer({ antialias: !isSoftwareRenderer(), preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    container.prepend(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x0b0f12);
    this.camera = new THREE.PerspectiveCamera(35, 1, 1e-4, 10);
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const key = new THREE.DirectionalLight(0xffffff, 1.6);
    key.position.set(1, 2, 3);
    this.camera.add(key);
    this.scene.add(this.camera);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.material = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.6, side: THREE.DoubleSide });
    this.parts = new Map();  // name -> { mesh, version, passive }
    this.dirty = true;
    this.frames = 0;
  }

  // Another object in the scene (moved by its owner, who calls touch() after).
  add(object) { this.scene.add(object); this.dirty = true; }
  touch() { this.dirty = true; }

  setTopology(msg, part = '') {
    const old = this.parts.get(part);
    if (old) { this.scene.remove(old.mesh); old.mesh.geometry.dispose(); }
    const g = new THREE.BufferGeometry();
    const n = msg.vertices;
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * n), 3));
    const colors = new Float32Array(3 * n).fill(0.95);
    g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    g.setIndex(msg.triangles);
    // Vertices only on tendon triangles keep the tendon's colour: the strain the daemon sends
    // there is the nearest fibers', which the tendon does not have.
    const tendon = new Set(msg.region_names.flatMap((r, i) => (/tendon/i.test(r) ? [i] : [])));
    const onMuscle = new Uint8Array(n);
    msg.triangle_region.forEach((r, t) => {
      if (tendon.has(r)) return;
      for (let k = 0; k < 3; ++k) onMuscle[msg.triangles[3 * t + k]] = 1;
    });
    const mesh = new THREE.Mesh(g, this.material);
    this.parts.set(part, {
      mesh, version: msg.mesh_version,
      passive: tendon.size ? onMuscle.map((m) => 1 - m) : new Uint8Array(n),
    });
    this.scene.add(mesh);
    this.fitted = false;
  }

  // positions: Float32Array(3n), m; strain: Float32Array(n) or null (rest shape).
  setShape(version, positions, strain, part = '') {
    const p = this.parts.get(part);
    if (!p || version !== p.version) return false;
    const g = p.mesh.geometry;
    if (positions.length !== g.attributes.position.array.length) return false;
    g.attributes.position.array.set(positions);
    g.attributes.position.needsUpdate = true;
    if (strain) {
      const c = g.attributes.color.array;
      for (let i = 0; i < strain.length; ++i) {
        if (p.passive[i]) scratch.copy(kTendon);
        else strainColor(strain[i], scratch);
        c[3 * i] = scratch.r; c[3 * i + 1] = scratch.g; c[3 * i + 2] = scratch.b;
      }
      g.attributes.color.needsUpdate = true;
    }
    g.computeVertexNormals();
    g.computeBoundingSphere();
    if (!this.fitted) this.fit();
    this.dirty = true;
    return true;
  }

  // Looks at the muscles from the side, their longest extent across the view.
  fit() {
    const box = new THREE.Box3();
    for (const { mesh } of this.parts.values()) {
      mesh.geometry.computeBoundingBox();
      box.union(mesh.geometry.boundingBox);
    }
    const size = new THREE.Vector3(), center = new THREE.Vector3();
    box.getSize(size);
    box.getCenter(center);
    const r = 0.5 * size.length();
    const axes = [size.x, size.y, size.z];
    const longest = axes.indexOf(Math.max(...axes));
    const side = new THREE.Vector3();
    side.setComponent((longest + 1) % 3, 1);
    const up = new THREE.Vector3();
    up.setComponent((longest + 2) % 3, 1);
    this.camera.up.copy(up);
    const dist = r / Math.tan((this.camera.fov * Math.PI) / 360) * 0.8;
    this.camera.position.copy(center).addScaledVector(side, dist);
    this.camera.near = dist / 100;
    this.camera.far = dist * 100;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(center);
    this.controls.update();
    this.fitted = true;
  }

  // Draws when something changed; returns whether it drew.
  render() {
    const el = this.renderer.domElement;
    const w = this.container.clientWidth, h = this.container.clientHeight;
    if (w > 0 && h > 0 && (el.width !== Math.floor(w * this.renderer.getPixelRatio()) ||
                           el.height !== Math.floor(h * this.renderer.getPixelRatio()))) {
      this.renderer.setSize(w, h, true);
      this.camera.aspect = w / h;
      this.camera.updateProjectionMatrix();
      this.dirty = true;
    }
    if (!this.dirty || this.parts.size === 0) return false;
    this.renderer.render(this.scene, this.camera);
    this.dirty = false;
    this.frames += 1;
    return true;
  }
}

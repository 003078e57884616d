// One hosted limb's panel: its muscles in one 3D view with the hinge's axis and the forearm
// turning by the joint's angle, the muscles' net torque under a target band with each muscle's
// torque (its share of it) beside, the angle and the co-contraction index. Fed by main.js with
// the bridge's "joint" messages for this limb and its muscles' surfaces (which their own panels
// show too).

import * as THREE from 'three';
import uPlot from 'uplot';

import { BandExercise } from './band.js';
import { bandControls } from './band_controls.js';
import { MeshView, STRAIN_RANGE } from './mesh_view.js';
import { AXIS, WINDOW_S, bandFill, bandStroke } from './plots.js';

const MUSCLE_COLOURS = ['#f5a623', '#4aa3ff', '#b48cff', '#ff7eb6', '#5fd3c9', '#c8d65b'];

function el(tag, cls, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text != null) e.textContent = text;
  return e;
}

// The joint's columns over the last WINDOW_S s of simulated time: t, angle (deg), net torque,
// co-contraction, and a torque column per muscle.
class JointHistory {
  constructor(muscles) { this.muscles = muscles; this.clear(); }
  clear() { this.t = []; this.angle = []; this.net = []; this.cc = []; this.torque = this.muscles.map(() => []); }
  append(m) {
    if (m.t.length === 0) return;
    const last = this.t.length ? this.t[this.t.length - 1] : -Infinity;
    let from = 0;
    if (m.t[0] < last - 0.5) this.clear();  // a new run
    else while (from < m.t.length && m.t[from] <= last) ++from;
    for (let i = from; i < m.t.length; ++i) {
      this.t.push(m.t[i]);
      this.angle.push((180 / Math.PI) * m.angle[i]);
      this.net.push(m.net[i]);
      this.cc.push(m.cc[i]);
      for (let k = 0; k < this.muscles.length; ++k) this.torque[k].push(m.torque[k][i]);
    }
    const cut = this.t[this.t.length - 1] - WINDOW_S;
    let k = 0;
    while (k < this.t.length && this.t[k] < cut) ++k;
    if (k > 0) for (const c of [this.t, this.angle, this.net, this.cc, ...this.torque]) c.splice(0, k);
  }
}

export class JointPanel {
  // `limb`: the bridge's { name, joint, muscles, axis, centre } of it (axis and centre in the
  // meshes' frame, m).
  constructor(parent, limb) {
    this.limb = limb;
    this.root = el('section', 'panel joint');
    this.root.dataset.limb = limb.name;
    const title = el('div', 'title');
    title.append(el('h2', null, `${limb.name} · ${limb.joint}`));
    this.angleText = el('span', 'facts angle', 'angle –');
    this.ccText = el('span', 'facts cc', 'co-contraction –');
    title.append(this.angleText, this.ccText);

    const meshBox = el('div', 'mesh');
    const legend = el('div', 'legend');
    legend.append(el('div', null, 'contractile strain · the hinge axis · the forearm'),
                  el('div', 'bar'), el('div', null, `-${STRAIN_RANGE}   0   +${STRAIN_RANGE}`));
    meshBox.append(legend);

    const readout = el('div', 'readout');
    this.torqueText = el('div', 'force', '–');
    this.shareText = el('div', 'share');
    this.musclesText = el('div', 'facts muscles');
    const plots = el('div', 'plots');
    this.root.append(title, meshBox, readout, plots);
    parent.prepend(this.root);  // the joint first: it is what the lab measures
    this.view = new MeshView(meshBox);
    this.forearm = null;  // made once the muscles' shapes say where the forearm lies

    this.band = new BandExercise();
    readout.append(this.torqueText, this.shareText, this.musclesText, bandControls(this.band, {
      unit: 'N m', step: 0.1, onChange: () => { this.plotsDirty = true; },
    }));
    this.history = new JointHistory(limb.muscles);
    this.pending = [];
    this.stats = { joints: 0, lastNet: null, lastAngleDeg: null, lastCc: null, lastTorques: null };
    this.plotsBox = plots;
    this.makePlots(plots);

  }

  makePlots(container) {
    const width = Math.max(300, container.clientWidth || 700);
    const xRange = (u, min, max) => [max - WINDOW_S, max];
    const muscleSeries = this.limb.muscles.map((name, k) => ({
      label: `${name} (N m)`, stroke: MUSCLE_COLOURS[k % MUSCLE_COLOURS.length], width: 1.5,
      points: { show: false },
    }));
    this.torque = new uPlot({
      width, height: 230,
      scales: { x: { time: false, range: xRange }, y: { range: (u, min, max) => {
        const b = this.band;
        const hi = Math.max(0.5, max, b.high ?? 0) * 1.1, lo = Math.min(-0.5, min, b.low ?? 0) * 1.1;
        return [lo, hi];
      } } },
      axes: [{ ...AXIS, label: 'simulated time (s)' }, { ...AXIS, label: 'joint torque (N m)', size: 60 }],
      series: [{ label: 't (s)' },
               { label: 'net (N m)', stroke: bandStroke(() => this.band), width: 3, points: { show: false } },
               ...muscleSeries],
      hooks: { drawClear: [bandFill(() => this.band)] },
      legend: { live: false },
    }, [[], [], ...this.limb.muscles.map(() => [])], container);
    this.angle = new uPlot({
      width, height: 130,
      scales: { x: { time: false, range: xRange }, y: { range: (u, min, max) => {
        const mid = 0.5 * (min + max), half = Math.max(2, 0.55 * (max - min));
        return [mid - half, mid + half];
      } } },
      axes: [{ ...AXIS }, { ...AXIS, label: 'angle (deg)', size: 60 }],
      series: [{ label: 't (s)' }, { label: 'angle (deg)', stroke: '#b48cff', width: 2, points: { show: false } }],
      legend: { show: false },
    }, [[], []], container);
    this.cc = new uPlot({
      width, height: 110,
      scales: { x: { time: false, range: xRange }, y: { range: [0, 1] } },
      axes: [{ ...AXIS }, { ...AXIS, label: 'co-contr.', size: 60 }],
      series: [{ label: 't (s)' }, { label: 'co-contraction', stroke: '#5fd3c9', width: 2, points: { show: false } }],
      legend: { show: false },
    }, [[], []], container);
  }

  // A muscle of the limb: its topology and its frames, drawn in this panel's one scene.
  onMuscleTopology(name, m) { this.view.setTopology(m, name); }
  onMuscleMesh(name, header, positions, strain) {
    if (!this.view.setShape(header.meshVersion, positions, strain, name)) return;
    this.stats.meshFrames = (this.stats.meshFrames ?? 0) + 1;
    if (!this.forearm && this.view.parts.size === this.limb.muscles.length) this.makeForearm();
  }

  // The hinge's axis through its centre, and the forearm: a rod from the centre away from the
  // muscles' middle (the forearm lies beyond the joint from the upper arm's muscles), square to
  // the axis, turned by the joint's angle about it (the right-hand rule, as the angle's sign).
  makeForearm() {
    const axis = new THREE.Vector3(...this.limb.axis).normalize();
    const centre = new THREE.Vector3(...this.limb.centre);
    const box = new THREE.Box3();
    for (const { mesh } of this.view.parts.values()) box.union(mesh.geometry.boundingBox);
    const middle = new THREE.Vector3(), size = new THREE.Vector3();
    box.getCenter(middle);
    box.getSize(size);
    const away = centre.clone().sub(middle);
    away.addScaledVector(axis, -away.dot(axis));
    if (away.lengthSq() < 1e-12) away.set(1, 0, 0).cross(axis);
    away.normalize();
    const length = 0.8 * Math.max(size.x, size.y, size.z);
    const axisLine = new THREE.Line(
      new THREE.BufferGeometry().setFromPoints([centre.clone().addScaledVector(axis, -0.3 * length),
                                                centre.clone().addScaledVector(axis, 0.3 * length)]),
      new THREE.LineBasicMaterial({ color: 0xf5a623 }));
    this.view.add(axisLine);
    const rod = new THREE.Mesh(new THREE.CylinderGeometry(0.015 * length, 0.015 * length, length, 12),
                               new THREE.MeshStandardMaterial({ color: 0x8a98a4, roughness: 0.8 }));
    rod.position.y = length / 2;  // the cylinder runs along its +y from the pivot
    this.forearm = new THREE.Group();
    this.forearm.add(rod);
    this.forearm.position.copy(centre);
    this.restQuaternion = new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), away);
    this.forearm.quaternion.copy(this.restQuaternion);
    this.axis = axis;
    this.view.add(this.forearm);
  }

  onJoint(m) {
    this.pending.push(m);
    this.stats.joints += m.t.length;
  }

  // Called once per animation frame; returns the messages drawn.
  frame(now) {
    const drawn = this.pending;
    this.pending = [];
    for (const m of drawn) {
      this.history.append(m);
      this.band.account({ t: m.t, f: m.net });  // the band is on the net torque
    }
    const w = this.plotsBox.clientWidth;
    if (w > 0 && Math.abs(w - this.torque.width) > 2) {
      this.torque.setSize({ width: w, height: 230 });
      this.angle.setSize({ width: w, height: 130 });
      this.cc.setSize({ width: w, height: 110 });
    }
    const h = this.history;
    if (drawn.length || this.plotsDirty) {
      this.plotsDirty = false;
      this.torque.setData([h.t, h.net, ...h.torque]);
      this.angle.setData([h.t, h.angle]);
      this.cc.setData([h.t, h.cc]);
      if (h.t.length) {
        const i = h.t.length - 1;
        this.stats.lastNet = h.net[i];
        this.stats.lastAngleDeg = h.angle[i];
        this.stats.lastCc = h.cc[i];
        this.stats.lastTorques = h.torque.map((c) => c[i]);
        let peak = 0;
        for (const v of h.net) peak = Math.max(peak, Math.abs(v));
        this.stats.recentPeakNet = peak;
      }
    }
    if (this.forearm && this.stats.lastAngleDeg != null &&
        this.stats.lastAngleDeg !== this.drawnAngleDeg) {
      this.drawnAngleDeg = this.stats.lastAngleDeg;
      const turn = new THREE.Quaternion().setFromAxisAngle(this.axis, (Math.PI / 180) * this.drawnAngleDeg);
      this.forearm.quaternion.multiplyQuaternions(turn, this.restQuaternion);
      this.stats.forearmDeg = this.drawnAngleDeg;
      this.view.touch();
    }
    const meshDrew = this.view.render();
    if (now - (this.readoutAt ?? 0) >= 100 && this.stats.lastNet != null) {
      this.readoutAt = now;
      const tau = this.stats.lastNet;
      const text = `${tau.toFixed(2)}<small> N m</small>`;
      if (this.torqueText.innerHTML !== text) this.torqueText.innerHTML = text;
      const cls = this.band.low == null ? 'force' : this.band.inBand(tau) ? 'force in' : 'force out';
      if (this.torqueText.className !== cls) this.torqueText.className = cls;
      const share = this.band.share();
      const shareHtml = share == null ? ''
        : `${Math.round(100 * share)}%<small> in band over ${this.band.total_s.toFixed(1)} s</small>`;
      if (this.shareText.innerHTML !== shareHtml) this.shareText.innerHTML = shareHtml;
      this.angleText.textContent = `angle ${this.stats.lastAngleDeg.toFixed(1)}°`;
      this.ccText.textContent = `co-contraction ${this.stats.lastCc.toFixed(2)}`;
      this.musclesText.textContent = this.limb.muscles
        .map((n, k) => `${n} ${this.stats.lastTorques[k].toFixed(2)} N m`).join(' · ');
    }
    return { drawn, meshDrew };
  }
}

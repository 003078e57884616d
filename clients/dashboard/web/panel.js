// One muscle's panel: status, the 3D surface, the big force readout and band exercise, and
// the plots. Fed by main.js with the bridge's messages for this muscle.

import { BandExercise } from './band.js';
import { bandControls } from './band_controls.js';
import { MeshView, STRAIN_RANGE } from './mesh_view.js';
import { History, Plots } from './plots.js';

const SILENT_AFTER_MS = 3000;  // the daemon publishes its status at 2 Hz

function el(tag, cls, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text != null) e.textContent = text;
  return e;
}

export class Panel {
  constructor(parent, name) {
    this.name = name;
    this.root = el('section', 'panel');
    this.root.dataset.muscle = name;
    const title = el('div', 'title');
    title.append(el('h2', null, name));
    this.badge = el('span', 'badge state', 'waiting');
    this.facts = el('span', 'facts');
    this.errorLine = el('span', 'error');
    title.append(this.badge, this.facts, this.errorLine);

    const meshBox = el('div', 'mesh');
    const legend = el('div', 'legend');
    legend.append(el('div', null, 'contractile strain'), el('div', 'bar'),
                  el('div', null, `-${STRAIN_RANGE}   0   +${STRAIN_RANGE}`));
    meshBox.append(legend);

    const readout = el('div', 'readout');
    this.forceText = el('div', 'force', '–');
    this.shareText = el('div', 'share');

    const plots = el('div', 'plots');
    this.root.append(title, meshBox, readout, plots);
    parent.append(this.root);

    this.band = new BandExercise();
    // The band is kept per muscle in this browser, so a reload (or a restart) keeps the
    // exercise's target.
    readout.append(this.forceText, this.shareText, bandControls(this.band, {
      unit: 'N', step: 1, storageKey: `myofem.band.${name}`, onChange: () => { this.plotsDirty = true; },
    }));
    this.history = new History();
    this.view = new MeshView(meshBox);
    this.plots = new Plots(plots, this.band);
    this.plotsBox = plots;
    this.statusAt = 0;
    this.status = null;
    this.lastState = null;
    this.pending = [];  // "states" messages not drawn yet
    this.stats = { states: 0, meshFrames: 0, lastForce: null, lastTime: null };

  }

  onTopology(m) { this.view.setTopology(m); }

  onMesh(header, positions, strain) {
    if (!this.view.setShape(header.meshVersion, positions, strain)) return;
    this.stats.meshFrames += 1;
    if (strain) {
      let lo = Infinity, hi = -Infinity;
      for (const e of strain) { lo = Math.min(lo, e); hi = Math.max(hi, e); }
      this.stats.strainMin = lo;
      this.stats.strainMax = hi;
    }
  }

  onStatus(m) {
    this.status = m;
    this.statusAt = performance.now();
    this.facts.textContent = `real time ×${m.real_time_factor.toFixed(2)} · deadline misses ${m.deadline_misses}` +
      ` · rejected frames ${m.rejected} · steps ${m.steps}` +
      (m.motion_stale ? ' · motion-stale: holding the last pose' : '');
    this.errorLine.textContent = m.last_error || '';
  }

  onStates(m) {
    this.pending.push(m);
    this.stats.states += m.t.length;
  }

  // Called once per animation frame; returns the "states" messages drawn in it.
  frame(now) {
    const state = !this.status ? 'waiting'
      : now - this.statusAt > SILENT_AFTER_MS ? 'silent' : this.status.state;
    if (this.badge.textContent !== state) {
      this.badge.textContent = state;
      this.badge.className = `badge state ${state}`;
    }
    const drawn = this.pending;
    this.pending = [];
    for (const m of drawn) {
      this.history.append(m);
      this.band.account(m);
    }
    const w = this.plotsBox.clientWidth;
    if (w > 0 && Math.abs(w - this.plots.force.width) > 2) this.plots.resize(w);
    const t0 = performance.now();
    if (drawn.length || this.plotsDirty) {
      this.plotsDirty = false;
      this.plots.update(this.history);
      const h = this.history;
      if (h.f.length) {
        this.stats.lastForce = h.f[h.f.length - 1];
        this.stats.lastTime = h.t[h.t.length - 1];
        this.stats.lastActivation = h.a[h.a.length - 1];
        let peak = 0;
        for (const f of h.f) peak = Math.max(peak, f);
        this.stats.recentPeakForce = peak;
      }
    }
    // The readouts change at most 10 times a second: readable, and each change re-lays out
    // text, which costs frames on a software renderer.
    if (now - (this.readoutAt ?? 0) >= 100 && this.stats.lastForce != null) {
      this.readoutAt = now;
      const f = this.stats.lastForce;
      const text = `${f.toFixed(1)}<small> N</small>`;
      if (this.forceText.innerHTML !== text) this.forceText.innerHTML = text;
      const cls = this.band.low == null ? 'force' : this.band.inBand(f) ? 'force in' : 'force out';
      if (this.forceText.className !== cls) this.forceText.className = cls;
      const share = this.band.share();
      const shareHtml = share == null ? ''
        : `${Math.round(100 * share)}%<small> in band over ${this.band.total_s.toFixed(1)} s</small>`;
      if (this.shareText.innerHTML !== shareHtml) this.shareText.innerHTML = shareHtml;
    }
    const t1 = performance.now();
    const meshDrew = this.view.render();
    const t2 = performance.now();
    this.stats.plotMs = 0.9 * (this.stats.plotMs ?? 0) + 0.1 * (t1 - t0);
    if (meshDrew) this.stats.meshMs = 0.9 * (this.stats.meshMs ?? 0) + 0.1 * (t2 - t1);
    return { drawn, meshDrew };
  }
}

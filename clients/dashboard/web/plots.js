// One muscle's live plots over the last WINDOW_S seconds of simulated time: tendon force with
// the target band behind it (the trace green inside, red outside), the muscle-tendon length
// under it (flat unless an attachment is driven), and excitation with activation. The history
// is a set of plain columns trimmed from the front.

import uPlot from 'uplot';

export const WINDOW_S = 10;
export { AXIS };

export class History {
  constructor() { this.clear(); }
  clear() { this.t = []; this.u = []; this.a = []; this.f = []; this.l = []; }
  // Appends a "states" message's columns; a time going back means a new run: start over.
  append(m) {
    if (m.t.length === 0) return;
    const last = this.t.length ? this.t[this.t.length - 1] : -Infinity;
    let from = 0;
    if (m.t[0] < last - 0.5) this.clear();
    else while (from < m.t.length && m.t[from] <= last) ++from;  // already have these
    for (let i = from; i < m.t.length; ++i) {
      this.t.push(m.t[i]); this.u.push(m.u[i]); this.a.push(m.a[i]); this.f.push(m.f[i]);
      this.l.push(1000 * m.l[i]);  // mm
    }
    const cut = this.t[this.t.length - 1] - WINDOW_S;
    let k = 0;
    while (k < this.t.length && this.t[k] < cut) ++k;
    if (k > 0) for (const c of [this.t, this.u, this.a, this.f, this.l]) c.splice(0, k);
  }
}

const AXIS = { stroke: '#8a98a4', grid: { stroke: '#263039' }, ticks: { stroke: '#263039' } };

// A trace whose colour follows its height against a target band: a vertical gradient with hard
// stops at the band's edges, so every point is green inside the band and red outside (white
// without a band). `band()` gives { low, high } in the plot's y units.
export function bandStroke(band) {
  return (u) => {
    const b = band();
    if (b.low == null || b.high == null) return '#e8eef2';
    const top = u.bbox.top, h = u.bbox.height;
    if (!(h > 0)) return '#e8eef2';
    const yHi = u.valToPos(b.high, 'y', true), yLo = u.valToPos(b.low, 'y', true);
    const g = u.ctx.createLinearGradient(0, top, 0, top + h);
    const at = (y) => Math.max(0, Math.min(1, (y - top) / h));
    g.addColorStop(0, '#ff5a4e');
    g.addColorStop(at(yHi), '#ff5a4e');
    g.addColorStop(at(yHi), '#2ecc71');
    g.addColorStop(at(yLo), '#2ecc71');
    g.addColorStop(at(yLo), '#ff5a4e');
    g.addColorStop(1, '#ff5a4e');
    return g;
  };
}

// The band itself, drawn behind the traces (a drawClear hook).
export function bandFill(band) {
  return (u) => {
    const b = band();
    if (b.low == null || b.high == null) return;
    const yHi = u.valToPos(b.high, 'y', true), yLo = u.valToPos(b.low, 'y', true);
    const top = Math.max(u.bbox.top, Math.min(yHi, yLo));
    const bottom = Math.min(u.bbox.top + u.bbox.height, Math.max(yHi, yLo));
    if (bottom <= top) return;
    u.ctx.save();
    u.ctx.fillStyle = 'rgba(46, 204, 113, 0.16)';
    u.ctx.fillRect(u.bbox.left, top, u.bbox.width, bottom - top);
    u.ctx.restore();
  };
}

export class Plots {
  constructor(container, band) {
    this.band = band;  // { low, high } in N, or low/high null: no band
    const width = Math.max(300, container.clientWidth || 700);
    const forceStroke = bandStroke(() => this.band);
    const drawBand = bandFill(() => this.band);
    const xRange = (u, min, max) => [max - WINDOW_S, max];
    this.force = new uPlot({
      width, height: 230,
      scales: { x: { time: false, range: xRange }, y: { range: (u, min, max) => {
        const b = this.band;
        const hi = Math.max(10, max, b.high ?? 0) * 1.1;
        return [Math.min(0, min), hi];
      } } },
      axes: [{ ...AXIS, label: 'simulated time (s)' }, { ...AXIS, label: 'tendon force (N)', size: 60 }],
      series: [{ label: 't (s)' }, { label: 'force (N)', stroke: forceStroke, width: 3, points: { show: false } }],
      hooks: { drawClear: [drawBand] },
      legend: { show: false },
    }, [[], []], container);
    this.length = new uPlot({
      width, height: 110,
      scales: { x: { time: false, range: xRange }, y: { range: (u, min, max) => {
        // At least 1 mm tall, so an isometric muscle's flat length stays a flat line.
        const mid = 0.5 * (min + max), half = Math.max(0.5, 0.55 * (max - min));
        return [mid - half, mid + half];
      } } },
      axes: [{ ...AXIS }, { ...AXIS, label: 'MTU length (mm)', size: 60 }],
      series: [{ label: 't (s)' }, { label: 'length (mm)', stroke: '#b48cff', width: 2, points: { show: false } }],
      legend: { show: false },
    }, [[], []], container);
    this.activation = new uPlot({
      width, height: 150,
      scales: { x: { time: false, range: xRange }, y: { range: [0, 1] } },
      axes: [{ ...AXIS }, { ...AXIS, label: 'u, a', size: 60 }],
      series: [{ label: 't (s)' },
               { label: 'excitation u', stroke: '#f5a623', width: 1.5, points: { show: false } },
               { label: 'activation a', stroke: '#4aa3ff', width: 2.5, points: { show: false } }],
      legend: { live: false },
    }, [[], [], []], container);
  }

  update(h) {
    this.force.setData([h.t, h.f]);
    this.length.setData([h.t, h.l]);
    this.activation.setData([h.t, h.u, h.a]);
  }

  resize(width) {
    this.force.setSize({ width, height: 230 });
    this.length.setSize({ width, height: 110 });
    this.activation.setSize({ width, height: 150 });
  }
}

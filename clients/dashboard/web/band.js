// The biofeedback exercise: a target-force band [low, high] (N) and, while an exercise runs,
// the share of simulated time the tendon force spent inside it.

export class BandExercise {
  constructor() {
    this.low = null;
    this.high = null;
    this.running = false;
    this.inside_s = 0;
    this.total_s = 0;
    this.lastT = null;
  }

  set(low, high) {
    if (!(Number.isFinite(low) && Number.isFinite(high)) || high <= low) {
      throw new Error('the band needs two forces, low below high');
    }
    this.low = low;
    this.high = high;
  }

  inBand(force) { return this.low != null && force >= this.low && force <= this.high; }

  start() { this.running = true; this.inside_s = 0; this.total_s = 0; this.lastT = null; }
  stop() { this.running = false; }

  // Counts a "states" message: each interval goes to the state that ends it.
  account(m) {
    if (!this.running || this.low == null) return;
    for (let i = 0; i < m.t.length; ++i) {
      const t = m.t[i];
      if (this.lastT != null) {
        const dt = t - this.lastT;
        if (dt > 0 && dt < 0.25) {  // longer: a gap (stale stream, restart), not exercise time
          this.total_s += dt;
          if (this.inBand(m.f[i])) this.inside_s += dt;
        }
      }
      this.lastT = t;
    }
  }

  share() { return this.total_s > 0 ? this.inside_s / this.total_s : null; }
}

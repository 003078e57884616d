// The biofeedback exercise's arithmetic (clients/dashboard/web/band.js), in Node: the share of
// simulated time inside the band, gaps left out, bad bands refused.

import assert from 'node:assert/strict';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const { BandExercise } = await import(pathToFileURL(path.join(here, '../../clients/dashboard/web/band.js')));

// A "states" message: times t (s) and forces f (N).
const states = (t, f) => ({ t, f });
let failures = 0;
function test(name, fn) {
  try { fn(); console.log(`ok   ${name}`); } catch (e) { failures += 1; console.log(`FAIL ${name}\n${e.stack}`); }
}

test('a force inside the band half of the time gives 50%', () => {
  const b = new BandExercise();
  b.set(100, 200);
  b.start();
  const t = [], f = [];
  for (let k = 0; k <= 1000; ++k) { t.push(0.002 * k); f.push(k <= 500 ? 150 : 250); }
  b.account(states(t.slice(0, 400), f.slice(0, 400)));  // split across messages
  b.account(states(t.slice(400), f.slice(400)));
  assert.ok(Math.abs(b.total_s - 2.0) < 1e-9, `total ${b.total_s}`);
  assert.ok(Math.abs(b.share() - 0.5) < 1e-9, `share ${b.share()}`);
});

test('the band edges count as inside', () => {
  const b = new BandExercise();
  b.set(100, 200);
  assert.equal(b.inBand(100), true);
  assert.equal(b.inBand(200), true);
  assert.equal(b.inBand(99.999), false);
  assert.equal(b.inBand(200.001), false);
});

test('nothing is counted before start, after stop, or across a gap', () => {
  const b = new BandExercise();
  b.set(0, 10);
  b.account(states([0, 0.1, 0.2], [5, 5, 5]));
  assert.equal(b.share(), null);
  b.start();
  b.account(states([1.0, 1.1], [5, 5]));      // 0.1 s inside
  b.account(states([3.0, 3.1], [50, 50]));    // a 1.9 s gap (stale stream), then 0.1 s outside
  assert.ok(Math.abs(b.total_s - 0.2) < 1e-9, `total ${b.total_s}`);
  assert.ok(Math.abs(b.share() - 0.5) < 1e-9);
  b.stop();
  b.account(states([3.2, 3.3], [5, 5]));
  assert.ok(Math.abs(b.total_s - 0.2) < 1e-9);
});

test('a restart of the exercise starts the share over', () => {
  const b = new BandExercise();
  b.set(0, 10);
  b.start();
  b.account(states([0, 1.0 / 8], [50, 50]));
  assert.equal(b.share(), 0);
  b.start();
  b.account(states([1, 1.1], [5, 5]));
  assert.equal(b.share(), 1);
});

test('a band that is not two forces, low below high, is refused', () => {
  const b = new BandExercise();
  assert.throws(() => b.set(200, 100), /low below high/);
  assert.throws(() => b.set(NaN, 100), /two forces/);
  assert.throws(() => b.set(100, 100), /low below high/);
  assert.equal(b.low, null);
});

console.log(failures ? `${failures} test(s) failed` : 'all tests passed');
process.exit(failures ? 1 : 0);

// What the browser tests share: checks counted as they print, a poll until a condition holds,
// and child processes logging into the test's own folder (killed by the test's end).

import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

let failed = 0;  // checks failed so far

/// Prints `what` as passed or failed, counts a failure; returns `ok`.
export function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failed += 1;
  return ok;
}

/// Polls `fn` every 100 ms until it gives a truthy value or `timeoutMs` passes, then checks
/// `what` by it (a failure shows the last value or error).
export async function eventually(what, fn, timeoutMs = 10000) {
  const end = Date.now() + timeoutMs;
  let last;
  while (Date.now() < end) {
    try { last = await fn(); if (last) return check(true, what); } catch (e) { last = e.message; }
    await sleep(100);
  }
  return check(false, `${what} (last: ${JSON.stringify(last)})`);
}

/// Child processes whose stdout and stderr go to `<dir>/<name>.log` (stdout also kept in
/// `p.output`); `p.exited` resolves to the exit code or signal. `children` holds those still
/// running, for the test to kill at its end.
export function processes(dir) {
  const children = new Set();
  function start(name, file, args) {
    const log = fs.openSync(path.join(dir, `${name}.log`), 'a');
    const p = spawn(file, args, { stdio: ['ignore', 'pipe', log] });
    p.output = '';
    p.stdout.on('data', (d) => { p.output += d; fs.appendFileSync(path.join(dir, `${name}.log`), d); });
    p.exited = new Promise((r) => p.on('exit', (code, sig) => { children.delete(p); r(code ?? sig); }));
    children.add(p);
    return p;
  }
  async function stop(p) {
    if (!children.has(p)) return p.exited;
    p.kill('SIGTERM');
    return p.exited;
  }
  return { start, stop, children };
}

// Pixels of a canvas in the page, read back through a 2D canvas (WebGL's too: the page keeps
// its drawing buffer). Returns counts of trace-green and trace-red pixels and a coarse
// luminance grid for comparing two moments.
export async function canvasPixels(page, selector) {
  return page.evaluate((sel) => {
    const src = document.querySelector(sel);
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    // Opaque pixels only: the band's translucent fill has the trace-green's colour too.
    const near = (i, r, gg, b) => d[i + 3] > 200 &&
      Math.abs(d[i] - r) + Math.abs(d[i + 1] - gg) + Math.abs(d[i + 2] - b) < 60;
    let green = 0, red = 0, lit = 0;
    const grid = new Array(32 * 16).fill(0);
    for (let y = 0; y < c.height; ++y) for (let x = 0; x < c.width; ++x) {
      const i = 4 * (y * c.width + x);
      if (near(i, 46, 204, 113)) green += 1;
      if (near(i, 255, 90, 78)) red += 1;
      const l = d[i] + d[i + 1] + d[i + 2];
      if (l > 120) lit += 1;
      grid[Math.floor((16 * y) / c.height) * 32 + Math.floor((32 * x) / c.width)] += l;
    }
    return { green, red, lit, total: c.width * c.height, grid };
  }, selector);
}
export const gridChange = (a, b) => a.grid.reduce((s, v, i) => s + Math.abs(v - b.grid[i]), 0) /
  Math.max(1, a.grid.reduce((s, v) => s + v, 0));

/// Runs the test's `main`, an exception a failed check; then closes the browser (`close`),
/// kills the children left, keeps `tmp` (the logs) only if a check failed, prints the verdict
/// and exits 1 on any failure.
export async function runTest(main, { tmp, children, close }) {
  try {
    await main();
  } catch (e) {
    check(false, `unexpected: ${e.stack}`);
  } finally {
    await close();
    for (const p of children) p.kill('SIGKILL');
    if (failed) console.log(`logs kept in ${tmp}`);
    else fs.rmSync(tmp, { recursive: true, force: true });
  }
  console.log(failed ? `${failed} check(s) failed` : 'all checks passed');
  process.exit(failed ? 1 : 0);
}

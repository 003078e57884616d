// What the browser tests share: checks counted as they print, a poll until a condition holds,
// and child processes logging into the test's own folder (killed by the test's end).

import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

let failed = 0;
/// The checks failed so far.
export const failures = () => failed;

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

// The dashboard in a real browser (Debian's chromium through playwright-core, headless),
// against real peers: myofemd serving the paper's muscle, fed by myofem-replay of the bundled
// recording, and myofem-dashboard bridging them to the page.
//
// Checks: the force plot and the mesh update (values and pixels change); the stale state shows
// when the replay stops and clears when it resumes; the target band colours the trace (green
// inside, red outside); the daemon killed with SIGKILL and restarted is picked up by the page,
// the monitor and the recorder (which notes the gap) without restarting them; the page
// reconnects by itself when the bridge restarts; off loopback a token is required and checked. Measures the page's frame rate and the delay from a
// MuscleState's publication to the frame that draws it; saves a screenshot.
//
//   node tests/browser/dashboard_test.mjs <build dir> <artifact dir>
// Environment: MYOFEM_CHROMIUM (default /usr/bin/chromium), MYOFEM_TEST_DOMAIN (default 61).

import { execFileSync } from 'node:child_process';
import crypto from 'node:crypto';
import net from 'node:net';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { canvasPixels, check, eventually, gridChange, processes, runTest, sleep } from './harness.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const build = path.resolve(process.argv[2] ?? path.join(root, 'build'));
const artifacts = path.resolve(process.argv[3] ?? path.join(build, 'test-artifacts'));
const webDir = path.join(root, 'clients/dashboard/web');
const { chromium } = createRequire(path.join(webDir, 'package.json'))('playwright-core');
const chromiumPath = process.env.MYOFEM_CHROMIUM ?? '/usr/bin/chromium';
const domain = Number(process.env.MYOFEM_TEST_DOMAIN ?? 61);
const port = 20000 + (process.pid % 20000);

const bin = {
  myofemd: process.env.MYOFEM_DAEMON ?? path.join(build, 'server/myofemd/myofemd'),
  replay: process.env.MYOFEM_REPLAY ?? path.join(build, 'clients/myofem-replay'),
  dashboard: process.env.MYOFEM_DASHBOARD ?? path.join(build, 'clients/myofem-dashboard'),
  record: process.env.MYOFEM_RECORD ?? path.join(build, 'clients/myofem-record'),
  monitor: process.env.MYOFEM_MONITOR ?? path.join(build, 'clients/myofem-monitor'),
};

const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'myofem-dashboard-test-'));
const { start, stop, children } = processes(tmp);

function daemonConfig() {
  const cfg = fs.readFileSync(path.join(root, 'config/myofemd.yaml'), 'utf8')
    .replace(/domain_id: 0/, `domain_id: ${domain}`)
    .replace(/config: cyclonedds-loopback.xml/, `config: ${root}/config/cyclonedds-loopback.xml`)
    .replace(/simulation: paper.yaml/, `simulation: ${root}/config/paper.yaml`)
    .replace(/\.\.\/data\//g, `${root}/data/`)
    // The page is watched live, on the wall clock: the real-time mode, which skips rather than
    // lag (a deterministic daemon on a busy machine was seconds behind the replay, so it went
    // stale seconds after the replay stopped and its time advanced slower than the page's).
    .replace(/deterministic: true/, 'deterministic: false');
  // A second muscle on the same stream, stepping every 8 ms (cheap on two cores): one panel
  // per muscle on the domain.
  const second = cfg.slice(cfg.indexOf('  - name: paper')).replace('name: paper', 'name: second')
    .replace(/step_s: [0-9.]+/, 'step_s: 0.008');
  const file = path.join(tmp, 'myofemd.yaml');
  // MYOFEM_ONE_MUSCLE=1 (bench/dashboard_figures): the demo's set-up, the paper muscle alone.
  fs.writeFileSync(file, process.env.MYOFEM_ONE_MUSCLE ? cfg : `${cfg.trimEnd()}\n${second}`);
  return file;
}

const replayArgs = ['--emg', path.join(root, 'data/emg/sample_emg.csv'), '--stream', 'emg0',
  '--frame-samples', '20', '--domain-id', String(domain), '--loop'];
const dashboardArgs = (extra = []) => ['--domain-id', String(domain), '--port', String(port), ...extra];


// A WebSocket client on a raw socket, so the test can stop reading (a browser too slow to
// keep up) and look at exactly what arrives: the kinds and seqs of the mesh messages.
function rawWebSocket(p, { host = `127.0.0.1:${p}`, origin = null, paused = false } = {}) {
  return new Promise((resolve, reject) => {
    const sock = net.connect(p, '127.0.0.1');
    const key = crypto.randomBytes(16).toString('base64');
    sock.once('connect', () => sock.write(`GET /ws HTTP/1.1\r\nHost: ${host}\r\n` +
      (origin ? `Origin: ${origin}\r\n` : '') +
      `Upgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: ${key}\r\n` +
      'Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: myofem-dashboard.v1\r\n\r\n'));
    // meshSeqs: per muscle id, the seqs of the frames received; ids: name -> id.
    const client = { sock, buf: Buffer.alloc(0), meshSeqs: {}, ids: {}, bytes: 0, upgraded: false };
    sock.on('error', reject);
    sock.on('close', () => { if (!client.upgraded) reject(new Error('closed before the upgrade')); });
    sock.on('data', (d) => {
      client.bytes += d.length;
      client.buf = Buffer.concat([client.buf, d]);
      if (!client.upgraded) {
        const i = client.buf.indexOf('\r\n\r\n');
        if (i < 0) return;
        const head = client.buf.subarray(0, i).toString();
        if (!head.startsWith('HTTP/1.1 101')) return reject(new Error(head));
        client.upgraded = true;
        client.buf = client.buf.subarray(i + 4);
        // Paused from the start, the socket's receive buffer stays at its initial size
        // (Linux grows it only while the reader keeps up).
        if (paused) sock.pause();
        resolve(client);
      }
      for (;;) {  // server frames: unmasked; lengths of 7, 16 or 64 bits
        const b = client.buf;
        if (b.length < 2) break;
        let len = b[1] & 0x7f, at = 2;
        if (len === 126) { if (b.length < 4) break; len = b.readUInt16BE(2); at = 4; }
        else if (len === 127) { if (b.length < 10) break; len = Number(b.readBigUInt64BE(2)); at = 10; }
        if (b.length < at + len) break;
        if ((b[0] & 0x0f) === 2 && len >= 32 && b.readUInt32LE(at) === 2) {
          const id = b.readUInt32LE(at + 4);
          (client.meshSeqs[id] ??= []).push(Number(b.readBigUInt64LE(at + 16)));
        } else if ((b[0] & 0x0f) === 1) {
          const m = JSON.parse(b.subarray(at, at + len).toString());
          if (m.type === 'muscles') for (const d of m.muscles) client.ids[d.name] = d.id;
        }
        client.buf = b.subarray(at + len);
      }
    });
  });
}

function rssKb(pid) {
  const m = /VmRSS:\s+(\d+)/.exec(fs.readFileSync(`/proc/${pid}/status`, 'utf8'));
  return m ? Number(m[1]) : NaN;
}

function percentile(a, q) {
  const s = [...a].sort((x, y) => x - y);
  return s[Math.min(s.length - 1, Math.floor(q * s.length))];
}

let browser;
async function main() {
  fs.mkdirSync(artifacts, { recursive: true });
  if (!check(fs.existsSync(chromiumPath), `chromium at ${chromiumPath} (apt-get install chromium)`)) return;
  for (const [k, f] of Object.entries(bin))
    if (!check(fs.existsSync(f), `${k} built at ${f}`)) return;

  let daemon = start('myofemd', bin.myofemd, ['run', '--config', daemonConfig()]);
  let bridge = start('dashboard', bin.dashboard, dashboardArgs());
  await eventually('the bridge prints its address', () => bridge.output.includes(`http://127.0.0.1:${port}/`));
  let replay = start('replay', bin.replay, replayArgs);

  browser = await chromium.launch({
    executablePath: chromiumPath, headless: true,
    args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update',
      // WebGL on SwiftShader (no GPU here); forcing --use-angle=swiftshader measured 4 frames/s
      // against 45 with chromium's own choice.
      '--no-first-run', '--enable-unsafe-swiftshader'],
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(e.message));
  await page.goto(`http://127.0.0.1:${port}/`);

  const panel = '[data-muscle="paper"]';
  const stat = () => page.evaluate(() => JSON.parse(JSON.stringify(window.myofem)));
  await eventually('a panel for the paper muscle', async () => (await page.$(panel)) != null);
  await eventually('the badge says running', async () => (await page.textContent(`${panel} .badge.state`)) === 'running', 20000);
  await eventually('force values arrive', async () => (await stat()).panels.paper.lastTime > 0.5, 20000);
  const two = !process.env.MYOFEM_ONE_MUSCLE;
  if (two) await eventually('a second panel for the second muscle, running', async () =>
    (await page.textContent('[data-muscle="second"] .badge.state')) === 'running' &&
    (await stat()).panels.second.lastTime > 0.5, 20000);

  // Values and pixels change over time: the muscle seen relaxed, then contracted (the
  // recording's bursts), must not look the same.
  const activation = async () => (await stat()).panels.paper.lastActivation;
  await eventually('the muscle relaxes between bursts', async () => (await activation()) < 0.05, 20000);
  const s1 = await stat();
  const mesh1 = await canvasPixels(page, `${panel} .mesh canvas`);
  const plot1 = await canvasPixels(page, `${panel} .plots canvas`);
  await sleep(1000);
  await eventually('the muscle contracts in a burst', async () => (await activation()) > 0.3, 20000);
  const s2 = await stat();
  const mesh2 = await canvasPixels(page, `${panel} .mesh canvas`);
  const plot2 = await canvasPixels(page, `${panel} .plots canvas`);
  const plotCount = await page.$$eval(`${panel} .plots .uplot`, (n) => n.length);
  check(plotCount === 3, `three plots: force, the muscle-tendon length under it, u and a (${plotCount})`);
  check(s2.panels.paper.lastTime > s1.panels.paper.lastTime + 0.5,
    `simulated time on the page advances (${s1.panels.paper.lastTime.toFixed(2)} -> ${s2.panels.paper.lastTime.toFixed(2)} s)`);
  check(s2.panels.paper.lastForce !== s1.panels.paper.lastForce,
    `force value changes (${s1.panels.paper.lastForce.toFixed(2)} -> ${s2.panels.paper.lastForce.toFixed(2)} N)`);
  if (two) check(s2.panels.second.lastTime > s1.panels.second.lastTime + 0.5 && s2.panels.second.meshFrames > s1.panels.second.meshFrames,
    `the second muscle's panel updates too (${s1.panels.second.lastTime.toFixed(2)} -> ${s2.panels.second.lastTime.toFixed(2)} s)`);
  // Some, not all: a page too busy to take every frame is sent the newest (by design).
  check(s2.panels.paper.meshFrames > s1.panels.paper.meshFrames + 5,
    `mesh frames arrive (${s2.panels.paper.meshFrames - s1.panels.paper.meshFrames} in ${(s2.panels.paper.lastTime - s1.panels.paper.lastTime).toFixed(1)} s)`);
  check(mesh1.lit > 0.01 * mesh1.total, `the muscle is drawn (${(100 * mesh1.lit / mesh1.total).toFixed(1)}% of the view lit)`);
  const meshChange = gridChange(mesh1, mesh2), plotChange = gridChange(plot1, plot2);
  check(meshChange > 0.002, `mesh pixels change (${(100 * meshChange).toFixed(2)}%)`);
  check(plotChange > 0.002, `force plot pixels change (${(100 * plotChange).toFixed(2)}%)`);
  check(plot2.green === 0 && plot2.red === 0, `no band: the trace is neither green nor red (${plot2.green}/${plot2.red})`);

  // A band across the middle of what the plot shows: the trace crosses it, some in, some out.
  await eventually('the plot shows a contraction', async () => (await stat()).panels.paper.recentPeakForce > 100, 20000);
  const peak = (await stat()).panels.paper.recentPeakForce;
  const low = 0.3 * peak, high = 0.7 * peak;
  await page.fill(`${panel} .band-low`, String(low.toFixed(1)));
  await page.fill(`${panel} .band-high`, String(high.toFixed(1)));
  await page.click(`${panel} .band-set`);
  await page.click(`${panel} .exercise`);
  await sleep(3000);
  const plot3 = await canvasPixels(page, `${panel} .plots canvas`);
  check(plot3.green > 50, `band set: trace pixels inside it are green (${plot3.green})`);
  check(plot3.red > 50, `band set: trace pixels outside it are red (${plot3.red})`);
  const share = await page.textContent(`${panel} .share`);
  check(/^\d+%/.test(share), `the in-band share is shown ("${share}")`);
  const forceClass = await page.getAttribute(`${panel} .force`, 'class');
  check(/force (in|out)/.test(forceClass), `the force readout is coloured by the band (${forceClass})`);

  // The band survives a reload of the page (kept in the browser per muscle).
  await page.reload();
  await eventually('after a reload the band is still set', async () =>
    Number(await page.inputValue(`${panel} .band-high`)) === Number(high.toFixed(1)) &&
    (await canvasPixels(page, `${panel} .plots canvas`)).green > 50, 20000);
  await page.click(`${panel} .exercise`);

  // Figures: frame rate and publication -> page delay over 5 s of steady streaming.
  // MYOFEM_MEASURE_S (bench/dashboard_figures) makes the window longer.
  const measureS = Number(process.env.MYOFEM_MEASURE_S ?? 5);
  const a = await stat();
  const t0 = Date.now();
  await sleep(1000 * measureS);
  const b = await stat();
  const fps = (1000 * (b.framesDrawn - a.framesDrawn)) / (Date.now() - t0);
  // The delays recorded inside the window (the page keeps the last 20 000 of each).
  const drawnD = b.delaysMs.slice(-(b.delaysTotal - a.delaysTotal));
  const recvD = b.receiveDelaysMs.slice(-(b.receiveTotal - a.receiveTotal));
  const bridgeD = b.bridgeDelaysMs.slice(-(b.receiveTotal - a.receiveTotal));
  const figures = {
    seconds: measureS, frames_per_s: fps,
    drawn_ms: { p50: percentile(drawnD, 0.5), p99: percentile(drawnD, 0.99), max: Math.max(...drawnD), n: drawnD.length },
    received_ms: { p50: percentile(recvD, 0.5), p99: percentile(recvD, 0.99), max: Math.max(...recvD), n: recvD.length },
    bridge_sent_ms: { p50: percentile(bridgeD, 0.5), p99: percentile(bridgeD, 0.99), max: Math.max(...bridgeD), n: bridgeD.length },
  };
  const fmt = (d) => `p50 ${d.p50.toFixed(1)} ms, p99 ${d.p99.toFixed(1)} ms, max ${d.max.toFixed(1)} ms (${d.n})`;
  console.log(`dashboard figures over ${measureS} s: ${fps.toFixed(1)} frames/s; MuscleState published -> sent by the bridge: ${fmt(figures.bridge_sent_ms)}; -> on the page: ${fmt(figures.received_ms)}; -> drawn: ${fmt(figures.drawn_ms)}`);
  fs.writeFileSync(path.join(artifacts, 'dashboard_figures.json'), JSON.stringify(figures, null, 2));
  check(b.framesDrawn > a.framesDrawn + 10, `the page keeps drawing (${b.framesDrawn - a.framesDrawn} frames in 5 s)`);
  await page.screenshot({ path: path.join(artifacts, 'dashboard.png') });
  console.log(`screenshot: ${path.join(artifacts, 'dashboard.png')}`);

  // A client that does not read for 10 s: the bridge keeps no backlog for it (its memory stays
  // flat) and, once it reads, it gets what the kernel buffers held, then the newest frames,
  // the hundreds published in between skipped.
  const rssBefore = rssKb(bridge.pid);
  const slow = await rawWebSocket(port, { paused: true });
  await sleep(10000);
  const rssPaused = rssKb(bridge.pid);
  slow.sock.resume();
  await sleep(3000);
  const seqs = slow.meshSeqs[slow.ids.paper] ?? [];
  let maxJump = 0, at = 0;
  for (let i = 1; i < seqs.length; ++i) if (seqs[i] - seqs[i - 1] > maxJump) { maxJump = seqs[i] - seqs[i - 1]; at = i; }
  const span = seqs.length ? seqs[at] - seqs[0] : 0;
  check(seqs.length - at > 30, `a raw WebSocket client gets mesh frames once it reads (${seqs.length - at} in 3 s)`);
  check(span > 200 && maxJump > 0.5 * span,
    `after 10 s without reading it skips to the newest (${at} buffered frames, then a jump of ${maxJump} seqs)`);
  slow.sock.destroy();

  // Without a token (loopback), a WebSocket from another site's page, or for a host name that
  // is not this machine's (a DNS-rebinding page), is refused.
  const refused = async (headers) => {
    try { (await rawWebSocket(port, headers)).sock.destroy(); return false; } catch { return true; }
  };
  check(!(await refused({ origin: `http://127.0.0.1:${port}` })), 'a WebSocket from the page\'s own origin is admitted');
  check(await refused({ origin: 'http://evil.example' }), 'a WebSocket from another site\'s page is refused');
  check(await refused({ host: `evil.example:${port}`, origin: `http://evil.example:${port}` }),
    'a WebSocket for a rebound host name (Host and Origin evil.example) is refused');

  // Stale when the replay stops; running again when a replay resumes.
  await stop(replay);
  await eventually('the badge says emg-stale once the replay stops', async () => (await page.textContent(`${panel} .badge.state`)) === 'emg-stale', 10000);
  replay = start('replay2', bin.replay, replayArgs);
  await eventually('the badge says running again when a replay resumes', async () => (await page.textContent(`${panel} .badge.state`)) === 'running', 15000);

  // The daemon is killed (SIGKILL) and started again while the recorder, the monitor and the
  // dashboard run on: the panel shows it silent, then running again from the new daemon's
  // first step (its time starts over, and the plot with it); the monitor follows it and the
  // recorder goes on recording, noting the restart in its gap table.
  const db = path.join(tmp, 'restart.db');
  const recorder = start('record', bin.record, ['--all', '--out', db, '--domain-id', String(domain)]);
  const monitor = start('monitor', bin.monitor, ['--ascii', '--domain-id', String(domain)]);
  await eventually('the monitor shows the muscle running', () => /paper +running/.test(monitor.output), 10000);
  await sleep(2000);
  const tOld = (await stat()).panels.paper.lastTime;
  daemon.kill('SIGKILL');
  check((await daemon.exited) === 'SIGKILL', 'myofemd killed with SIGKILL');
  const monitorBefore = monitor.output.length;
  await eventually('the badge says silent while no daemon answers', async () => (await page.textContent(`${panel} .badge.state`)) === 'silent', 10000);
  daemon = start('myofemd2', bin.myofemd, ['run', '--config', daemonConfig()]);
  await eventually('the badge says running with the restarted daemon', async () => (await page.textContent(`${panel} .badge.state`)) === 'running', 30000);
  let tNew = null;
  await eventually(`its states are plotted from its own start (the old run ended at ${tOld.toFixed(1)} s)`, async () => {
    tNew = (await stat()).panels.paper.lastTime;
    return tNew < tOld - 5;
  }, 15000);
  await eventually('and advance', async () => (await stat()).panels.paper.lastTime > tNew + 0.5, 10000);
  const stepsSeen = (text) => [...text.matchAll(/ {2}paper: daemon [^\n]*; steps (\d+)/g)].map((m) => Number(m[1]));
  await eventually('the monitor follows the new daemon (its step count starts over and grows)', () => {
    const before = stepsSeen(monitor.output.slice(0, monitorBefore));
    const after = stepsSeen(monitor.output.slice(monitorBefore));
    const restart = after.findIndex((n) => n < before[before.length - 1]);
    return restart >= 0 && after[after.length - 1] > after[restart] + 100 &&
      /paper +running/.test(monitor.output.slice(monitor.output.lastIndexOf('myofem-monitor:')));
  }, 10000);
  check((await stop(monitor)) === 0, 'myofem-monitor exits 0 on SIGTERM');
  check((await stop(recorder)) === 0, 'myofem-record exits 0 on SIGTERM');
  const sql = (q) => execFileSync('sqlite3', [db, q], { encoding: 'utf8' }).trim();
  const stateTopic = "(SELECT id FROM topic WHERE name = 'rt/myofem/paper/state')";
  const restarts = sql(`SELECT count(*) FROM gap WHERE topic_id = ${stateTopic} AND kind = 'restart'`);
  check(restarts === '1', `the recording notes the daemon's restart in its gap table (${restarts} restart of the state topic)`);
  const [statesBefore, statesAfter] = sql(`SELECT (SELECT count(*) FROM muscle_state WHERE topic_id = g.topic_id AND receive_ns <= g.receive_before_ns), (SELECT count(*) FROM muscle_state WHERE topic_id = g.topic_id AND receive_ns >= g.receive_after_ns) FROM gap g WHERE topic_id = ${stateTopic} AND kind = 'restart'`).split('|').map(Number);
  check(statesBefore > 100 && statesAfter > 100, `and holds the states from both daemons (${statesBefore} before the kill, ${statesAfter} after the restart)`);
  check(fs.readFileSync(path.join(tmp, 'record.log'), 'utf8').includes('rt/myofem/paper/state: a new publisher'),
    'the recorder says it saw a new publisher of the state');

  check(consoleErrors.length === 0, `no errors in the page's console (${consoleErrors.slice(0, 3).join(' | ')})`);

  // The bridge restarts: the page shows it and reconnects by itself.
  const before = await stat();
  check((await stop(bridge)) === 0, 'myofem-dashboard exits 0 on SIGTERM');
  await eventually('the page shows the lost connection', async () => (await page.textContent('#connection')).startsWith('reconnecting'), 5000);
  bridge = start('dashboard2', bin.dashboard, dashboardArgs());
  await eventually('the page reconnects to the restarted bridge', async () => {
    const s = await stat();
    return s.connected && s.connects > before.connects;
  }, 15000);
  const t1 = (await stat()).panels.paper.lastTime;
  await eventually('and data flows again', async () => (await stat()).panels.paper.lastTime > t1 + 0.5, 10000);
  await stop(bridge);

  // Off loopback a token is required; the page must present it.
  const open = start('dashboard-open', bin.dashboard, dashboardArgs(['--bind', '0.0.0.0']));
  const code = await open.exited;
  const log = fs.readFileSync(path.join(tmp, 'dashboard-open.log'), 'utf8');
  check(code === 1 && log.includes('--token'), `--bind 0.0.0.0 without a token exits 1 naming --token (${code})`);
  const exitsWith = async (name, extra, text) => {
    const p = start(name, bin.dashboard, dashboardArgs(extra));
    const c = await p.exited;
    const out = fs.readFileSync(path.join(tmp, `${name}.log`), 'utf8');
    return check(c === 1 && out.includes(text), `${extra.join(' ')}: exits 1 saying "${text}" (${c})`);
  };
  await exitsWith('dashboard-badtoken', ['--bind', '0.0.0.0', '--token', "it's-a-long-token"], 'is not accepted');
  await exitsWith('dashboard-noaddr', ['--bind', '192.0.2.1', '--token', 'auto'], 'Cannot assign requested address');
  await exitsWith('dashboard-noroot', ['--web-root', tmp], "--web-root is the page's folder");
  const token = 'correct-horse-battery-staple';
  bridge = start('dashboard-token', bin.dashboard, dashboardArgs(['--bind', '0.0.0.0', '--token', token]));
  await eventually('the token bridge prints its address with the token', () => bridge.output.includes(`?token=${token}`));
  const wsOpens = async (query) => page.evaluate(([p, q]) => new Promise((resolve) => {
    const ws = new WebSocket(`ws://127.0.0.1:${p}/ws${q}`, 'myofem-dashboard.v1');
    ws.onopen = () => { ws.close(); resolve(true); };
    ws.onerror = () => resolve(false);
  }), [port, query]);
  const page2 = await browser.newPage();
  await page2.goto(`http://127.0.0.1:${port}/?token=${token}`);
  check(!(await wsOpens('')), 'a WebSocket without the token is refused');
  check(!(await wsOpens('?token=wrong-token-wrong-token')), 'a WebSocket with a wrong token is refused');
  check(await wsOpens(`?token=${token}`), 'a WebSocket with the token is admitted');
  await exitsWith('dashboard-inuse', [], 'Address already in use');
  await eventually('the page opened with ?token= shows the muscle', async () => (await page2.textContent('[data-muscle="paper"] .badge.state')) === 'running', 15000);

  await stop(replay);
  check((await stop(bridge)) === 0, 'the token bridge exits 0 on SIGTERM');
  check((await stop(daemon)) === 0, 'myofemd exits 0 on SIGTERM');
}

await runTest(main, { tmp, children, close: () => browser?.close() });

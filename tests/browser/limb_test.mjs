// A hosted limb in the dashboard, in a real browser (Debian's chromium through playwright-core,
// headless), against real peers: myofemd hosting config/limb-paper.yaml's two muscles on one
// hinge, driven by an angle stream (0 to 23 degrees and back every 2 s), fed by myofem-replay of
// the bundled two-channel agonist-antagonist EMG and of the angle, and myofem-dashboard bridging
// them to the page.
//
// Checks: the joint's panel appears beside each muscle's, with both muscles in its 3D view and
// the forearm turning with the angle (its pixels change); its net torque, angle and
// co-contraction arrive and change; the net torque the page shows is the sum of the muscles'
// torques it shows (to the 9 digits the bridge's JSON carries); the two muscles alternate (each in turn pulls most); the torque
// plot's pixels change; a target band on the net torque colours the trace. Saves a screenshot.
//
//   node tests/browser/limb_test.mjs <build dir> <artifact dir>
// Environment: MYOFEM_CHROMIUM (default /usr/bin/chromium), MYOFEM_TEST_DOMAIN (default 62).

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
const domain = Number(process.env.MYOFEM_TEST_DOMAIN ?? 62);
const port = 20000 + ((process.pid + 7919) % 20000);

const bin = {
  myofemd: process.env.MYOFEM_DAEMON ?? path.join(build, 'server/myofemd/myofemd'),
  replay: process.env.MYOFEM_REPLAY ?? path.join(build, 'clients/myofem-replay'),
  dashboard: process.env.MYOFEM_DASHBOARD ?? path.join(build, 'clients/myofem-dashboard'),
};

const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'myofem-limb-test-'));
const { start, stop, children } = processes(tmp);

// config/myofemd-limb.yaml on the test's domain, its files by absolute path, deterministic (its
// default): every step takes its angle sample. (In the real-time mode a step whose angle sample
// is late holds the last angle, and the catch-up after a 65 ms hold turned the paper tendons'
// insertion 1.6 degrees in one step: 4 kN spikes, seen in this test's plot on a busy machine.)
function daemonConfig() {
  const limb = fs.readFileSync(path.join(root, 'config/limb-paper.yaml'), 'utf8')
    .replace(/simulation: paper.yaml/g, `simulation: ${root}/config/paper.yaml`)
    .replace(/  mode: isometric/, '  mode: driven');
  fs.writeFileSync(path.join(tmp, 'limb.yaml'), limb);
  const cfg = fs.readFileSync(path.join(root, 'config/myofemd-limb.yaml'), 'utf8')
    .replace(/domain_id: 0/, `domain_id: ${domain}`)
    .replace(/config: cyclonedds-loopback.xml/, `config: ${root}/config/cyclonedds-loopback.xml`)
    .replace(/limb: limb-paper.yaml/, `limb: ${path.join(tmp, 'limb.yaml')}`)
    .replace(/\.\.\/data\//g, `${root}/data/`);
  const file = path.join(tmp, 'myofemd.yaml');
  fs.writeFileSync(file, cfg);
  return file;
}


let browser;
async function main() {
  fs.mkdirSync(artifacts, { recursive: true });
  if (!check(fs.existsSync(chromiumPath), `chromium at ${chromiumPath} (apt-get install chromium)`)) return;
  for (const [k, f] of Object.entries(bin))
    if (!check(fs.existsSync(f), `${k} built at ${f}`)) return;

  const daemon = start('myofemd', bin.myofemd, ['run', '--config', daemonConfig()]);
  const bridge = start('dashboard', bin.dashboard, ['--domain-id', String(domain), '--port', String(port)]);
  await eventually('the bridge prints its address', () => bridge.output.includes(`http://127.0.0.1:${port}/`));
  // The angle: 0 to 0.4 rad and back every 2 s, over the recording's 15 s, at 100 Hz.
  const angleFile = path.join(tmp, 'angle.csv');
  let rows = 'time_s,elbow_rad\n';
  for (let i = 0; i <= 1500; ++i) rows += `${(i / 100).toFixed(2)},${(0.2 * (1 - Math.cos((2 * Math.PI * i) / 200))).toFixed(6)}\n`;
  fs.writeFileSync(angleFile, rows);
  const replay = start('replay', bin.replay, ['--emg', path.join(root, 'data/emg/agonist_antagonist.csv'),
    '--stream', 'emg0', '--frame-samples', '20', '--domain-id', String(domain), '--loop',
    '--motion', angleFile, '--muscle', 'paper_pair']);

  browser = await chromium.launch({
    executablePath: chromiumPath, headless: true,
    args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update',
      '--no-first-run', '--enable-unsafe-swiftshader'],
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(e.message));
  await page.goto(`http://127.0.0.1:${port}/`);

  const panel = '[data-limb="paper_pair"]';
  const joint = async () => (await page.evaluate(() => JSON.parse(JSON.stringify(window.myofem)))).joints.paper_pair;
  await eventually('a joint panel for the limb', async () => (await page.$(panel)) != null, 30000);
  await eventually('a panel for each of its muscles',
    async () => (await page.$('[data-muscle="flexor"]')) != null && (await page.$('[data-muscle="extensor"]')) != null);
  await eventually('joint states arrive', async () => (await joint()).joints > 200, 30000);
  const title = await page.textContent(`${panel} h2`);
  check(title.includes('paper_pair') && title.includes('hinge'), `the panel names the limb and its hinge (${title})`);

  // The net torque on the page is the sum of the muscles' torques on the page (the bridge's
  // JSON carries 9 significant digits: each value within 5e-9 of its own size).
  let sums = 0, sumsEqual = 0;
  for (let i = 0; i < 10; ++i) {
    const j = await joint();
    if (j.lastTorques?.length === 2) {
      sums += 1;
      const [a, b] = j.lastTorques;
      const scale = Math.max(Math.abs(a), Math.abs(b), Math.abs(j.lastNet));
      if (Math.abs(j.lastNet - (a + b)) <= 1.5e-8 * scale) sumsEqual += 1;
    }
    await sleep(100);
  }
  check(sums === 10 && sumsEqual === sums, `net torque = flexor's + extensor's to 9 digits (${sumsEqual} of ${sums})`);

  // The pattern alternates: the flexor's torque is positive about the axis, the extensor's
  // negative; each side in turn pulls most.
  let flexorLeads = false, extensorLeads = false;
  const plot1 = await canvasPixels(page, `${panel} .plots canvas`);
  const end = Date.now() + 20000;
  while (Date.now() < end && !(flexorLeads && extensorLeads)) {
    const j = await joint();
    if (j.lastTorques[0] > 0.5 && j.lastNet > 0.5) flexorLeads = true;
    if (j.lastTorques[1] < -0.5 && j.lastNet < -0.5) extensorLeads = true;
    await sleep(100);
  }
  check(flexorLeads, 'the flexor leads in its bursts (net torque > 0.5 N m)');
  check(extensorLeads, 'the extensor leads in its bursts (net torque < -0.5 N m)');
  const j = await joint();
  check(j.lastCc >= 0 && j.lastCc <= 1, `co-contraction in [0, 1] (${j.lastCc})`);
  // The forearm follows the angle stream: seen bent, then nearly straight, it looks different.
  const view = `${panel} .mesh canvas`;
  await eventually('both muscles drawn in the joint\'s view', async () => (await joint()).meshFrames > 20);
  await eventually('the joint bends past 18 degrees', async () => (await joint()).lastAngleDeg > 18, 10000);
  const bent = await canvasPixels(page, view);
  await eventually('and straightens below 5 degrees', async () => (await joint()).lastAngleDeg < 5, 10000);
  const straight = await canvasPixels(page, view);
  check(gridChange(bent, straight) > 0, 'the 3D view redraws as the forearm turns');
  const drawn = await joint();
  check(drawn.forearmDeg != null && Math.abs(drawn.forearmDeg - drawn.lastAngleDeg) < 1e-9,
    `the forearm is drawn at the joint's angle (${drawn.forearmDeg} deg, the angle ${drawn.lastAngleDeg})`);
  const plot2 = await canvasPixels(page, `${panel} .plots canvas`);
  check(gridChange(plot1, plot2) > 0, 'the torque plot redraws as the torque changes');
  const plots = await page.$$eval(`${panel} .plots .uplot`, (n) => n.length);
  check(plots === 3, `three plots: torque (net and each muscle's), angle, co-contraction (${plots})`);

  // A target band on the net torque, around half its recent swing: the trace turns green
  // inside it, red outside.
  const half = (0.5 * (await joint()).recentPeakNet).toFixed(2);
  await page.fill(`${panel} .band-low`, `-${half}`);
  await page.fill(`${panel} .band-high`, half);
  await page.click(`${panel} .band-set`);
  await page.click(`${panel} .exercise`);
  await sleep(1500);
  const banded = await canvasPixels(page, `${panel} .plots canvas`);
  check(banded.green > 50 && banded.red > 50, `the band colours the net torque (green ${banded.green}, red ${banded.red} px)`);
  const share = await page.textContent(`${panel} .share`);
  check(/% in band over/.test(share), `the share of time in the band shows (${share})`);
  await page.locator(panel).screenshot({ path: path.join(artifacts, 'limb-joint-panel.png') });
  await page.screenshot({ path: path.join(artifacts, 'limb-dashboard.png'), fullPage: true });
  check(consoleErrors.length === 0,
    `no errors in the page's console (${consoleErrors.length}: ${consoleErrors.slice(0, 3).join(' | ')})`);

  await stop(replay);
  check((await stop(bridge)) === 0, 'the bridge exits 0 on SIGTERM');
  check((await stop(daemon)) === 0, 'myofemd exits 0 on SIGTERM');
}

await runTest(main, { tmp, children, close: () => browser?.close() });

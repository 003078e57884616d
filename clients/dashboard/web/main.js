// The dashboard page: one Panel per muscle the bridge reports and one JointPanel per limb, fed
// over one WebSocket, drawn once per animation frame. window.myofem holds the page's own figures (frame rate, the delay
// from a MuscleState's publication to the frame that shows it) for people and for the test.

import { Connection } from './connection.js';
import { JointPanel } from './joint_panel.js';
import { Panel } from './panel.js';

const panels = new Map();   // name -> Panel
let byId = new Map();       // the bridge's muscle id -> Panel, per connection
const jointPanels = new Map();  // limb name -> JointPanel
let limbsById = new Map();      // the bridge's limb id -> JointPanel, per connection
let limbOfMuscle = new Map();   // the bridge's muscle id -> [its limb's name, its name]
const topologies = new Map();   // the bridge's muscle id -> its last "topology" message
const DELAYS_KEPT = 20000;

const stats = {
  connected: false, connects: 0, framesDrawn: 0, fps: 0,
  delaysMs: [],         // published -> drawn, one per "states" message drawn
  receiveDelaysMs: [],  // published -> received by the page
  bridgeDelaysMs: [],   // published -> sent by the bridge
  delaysTotal: 0, receiveTotal: 0,
  panels: {},
  joints: {},
};
window.myofem = stats;

function panelFor(name) {
  let p = panels.get(name);
  if (!p) {
    document.getElementById('empty')?.remove();
    p = new Panel(document.getElementById('panels'), name);
    panels.set(name, p);
    stats.panels[name] = p.stats;
  }
  return p;
}

function jointPanelFor(limb) {
  let p = jointPanels.get(limb.name);
  if (!p || p.limb.joint !== limb.joint || p.limb.muscles.join() !== limb.muscles.join()) {
    p?.root.remove();
    document.getElementById('empty')?.remove();
    p = new JointPanel(document.getElementById('panels'), limb);
    jointPanels.set(limb.name, p);
    stats.joints[limb.name] = p.stats;
    // Its muscles' surfaces may have come before the limb did: give it their topologies.
    for (const [id, [of, name]] of limbOfMuscle)
      if (of === limb.name && topologies.has(id)) p.onMuscleTopology(name, topologies.get(id));
  }
  return p;
}

function onMessage(m) {
  if (m.type === 'muscles') {
    byId = new Map(m.muscles.map((d) => [d.id, panelFor(d.name)]));
    limbOfMuscle = new Map(m.muscles.filter((d) => d.limb).map((d) => [d.id, [d.limb, d.name]]));
    return;
  }
  if (m.type === 'limbs') {
    limbsById = new Map(m.limbs.map((d) => [d.id, jointPanelFor(d)]));
    return;
  }
  if (m.type === 'joint') {
    limbsById.get(m.limb_id)?.onJoint(m);
    return;
  }
  const p = byId.get(m.muscle_id);
  if (!p) return;
  if (m.type === 'topology') {
    p.onTopology(m);
    topologies.set(m.muscle_id, m);
    const [limb, name] = limbOfMuscle.get(m.muscle_id) ?? [];
    if (limb) jointPanels.get(limb)?.onMuscleTopology(name, m);
  }
  else if (m.type === 'status') p.onStatus(m);
  else if (m.type === 'states') {
    stats.receiveTotal += 1;
    stats.bridgeDelaysMs.push(m.sent_ms - m.published_ms);
    if (stats.bridgeDelaysMs.length > DELAYS_KEPT) stats.bridgeDelaysMs.shift();
    stats.receiveDelaysMs.push(performance.timeOrigin + performance.now() - m.published_ms);
    if (stats.receiveDelaysMs.length > DELAYS_KEPT) stats.receiveDelaysMs.shift();
    p.onStates(m);
  }
}

// Binary: MeshHeader (32 bytes, little-endian), then float32 xyz per vertex, then float32
// strain per vertex for frames (kind 2); rest positions (kind 1) have no strain.
function onBinary(buf) {
  if (buf.byteLength < 32) return;
  const v = new DataView(buf);
  const kind = v.getUint32(0, true), id = v.getUint32(4, true);
  const meshVersion = v.getUint32(8, true), n = v.getUint32(12, true);
  const expect = 32 + 4 * (kind === 2 ? 4 * n : 3 * n);
  if (buf.byteLength !== expect) return;
  const p = byId.get(id);
  if (!p) return;
  const positions = new Float32Array(buf, 32, 3 * n);
  const strain = kind === 2 ? new Float32Array(buf, 32 + 12 * n, n) : null;
  const header = { kind, meshVersion, seq: Number(v.getBigUint64(16, true)) };
  p.onMesh(header, positions, strain);
  const [limb, name] = limbOfMuscle.get(id) ?? [];
  if (limb) jointPanels.get(limb)?.onMuscleMesh(name, header, positions, strain);
}

const badge = document.getElementById('connection');
const conn = new Connection({
  onMessage, onBinary,
  onState: (state, retryMs) => {
    stats.connected = state === 'connected';
    stats.connects = conn.connects;
    badge.textContent = state === 'connected' ? 'connected' : `reconnecting in ${(retryMs / 1000).toFixed(1)} s`;
    badge.className = `badge ${state}`;
  },
});
conn.open();

const pageStats = document.getElementById('page-stats');
let fpsFrames = 0, fpsSince = performance.now();

function median(a) {
  if (!a.length) return null;
  const s = [...a].sort((x, y) => x - y);
  return s[Math.floor(s.length / 2)];
}

function tick(now) {
  let drewAny = false;
  const wallNow = performance.timeOrigin + performance.now();  // not `now`: the frame's start
  for (const p of [...jointPanels.values(), ...panels.values()]) {
    const { drawn, meshDrew } = p.frame(now);
    if (drawn.length || meshDrew) drewAny = true;
    for (const m of drawn) {
      if (m.published_ms == null) continue;  // a joint's batch: the delay is its muscles'
      stats.delaysTotal += 1;
      stats.delaysMs.push(wallNow - m.published_ms);
      if (stats.delaysMs.length > DELAYS_KEPT) stats.delaysMs.shift();
    }
  }
  if (drewAny) { stats.framesDrawn += 1; fpsFrames += 1; }
  if (now - fpsSince >= 1000) {
    stats.fps = (1000 * fpsFrames) / (now - fpsSince);
    fpsFrames = 0;
    fpsSince = now;
    const d = median(stats.delaysMs.slice(-200));
    pageStats.textContent = `${stats.fps.toFixed(0)} frames/s` + (d == null ? '' : ` · state→page ${d.toFixed(0)} ms`);
  }
  requestAnimationFrame(tick);
}
requestAnimationFrame(tick);

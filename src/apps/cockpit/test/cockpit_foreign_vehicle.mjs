// node-mavlink as an independent vehicle (an autopilot that is not mavoid's: ArduPilot's id,
// no mavoid dialect) against mavoid cockpit on loopback: the cockpit follows it from standard
// messages alone, uploads a plan made on its page with the standard mission protocol (the
// vehicle checks every frame and item), sends standard commands, and refuses the dialect's
// pop-up for a vehicle that never announced it; garbage, damaged frames and a MISSION_COUNT of
// 65 535 followed by silence leave it working. Bounded in time.
// Usage: node cockpit_foreign_vehicle.mjs MAVOID SOURCE_DIR WORK_DIR
import { createRequire } from 'node:module';
import dgram from 'node:dgram';
import { existsSync, rmSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { checker, freePort, run, sleep } from './harness.mjs';

const [mavoid, sourceDir, work] = process.argv.slice(2);
const require = createRequire(path.resolve(sourceDir, 'src/link/node/package.json'));
let mavlink;
try {
  mavlink = require('node-mavlink');
} catch {
  console.error('cockpit_foreign_vehicle: node-mavlink is not installed; run scripts/install-node-test-deps.sh');
  process.exit(1);
}
const { MavLinkProtocolV2, x25crc, minimal, common } = mavlink;
const registry = { ...minimal.REGISTRY, ...common.REGISTRY };
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const { failures, check } = checker();

const udpPort = await freePort('udp'), httpPort = await freePort('tcp');
const base = `http://127.0.0.1:${httpPort}`;
// The cockpit's map: Fig. 10's open field, whose origin the vehicle flies over.
const cockpit = run(mavoid, ['cockpit', '--scenario', path.join(sourceDir, 'scenarios/fig10.yaml'), '--mavlink',
  `udpin:127.0.0.1:${udpPort}`, '--http', `127.0.0.1:${httpPort}`, '--tlog', path.join(work, 'link.tlog'), '--duration', '30', '--quiet']);
const hardStop = setTimeout(() => { check(false, 'the test took more than 90 s'); cockpit.p.kill('SIGKILL'); }, 90000);
await sleep(800);

// --- the vehicle ------------------------------------------------------------------------------
const socket = dgram.createSocket('udp4');
await new Promise((r) => socket.bind(0, '127.0.0.1', r));
const me = new MavLinkProtocolV2(7, 1);  // system 7, an autopilot
let seq = 0;
const make = (clazz, fields) => {
  const m = new clazz();
  for (const f of clazz.FIELDS) m[f.name] = f.type.startsWith('char') ? '' : f.length ? new Array(f.length).fill(0) : f.type.endsWith('64_t') ? 0n : 0;
  return Object.assign(m, fields);
};
const send = (msg) => socket.send(me.serialize(msg, seq++ & 255), udpPort, '127.0.0.1');
const heard = [];
let badFrames = 0;
socket.on('message', (buf) => {
  let i = 0;
  while (i < buf.length) {
    if (buf[i] !== 0xfd) { badFrames++; break; }
    const len = buf[i + 1], frame = buf.subarray(i, i + 12 + len), id = frame.readUIntLE(7, 3), clazz = registry[id];
    if (!clazz || frame.readUInt16LE(10 + len) !== x25crc(frame, 1, 2, clazz.MAGIC_NUMBER)) badFrames++;
    else heard.push({ name: clazz.MSG_NAME, msg: new MavLinkProtocolV2().data(frame.subarray(10, 10 + len), clazz), sys: frame[5] });
    i += 12 + len;
  }
});
// Where it flies: north from Fig. 10's start at 40 m, reporting at 10 Hz, over the origin the
// cockpit converts about (its world says which).
let north = 40, mode = 0;
const mission = { expected: 0, items: [] };
const world = await (await fetch(`${base}/api/world`)).json();
if (!world.origin) { console.error('cockpit_foreign_vehicle: the cockpit\'s world has no origin'); process.exit(1); }
const origin = { lat: world.origin.lat_deg, lon: world.origin.lon_deg, alt: world.origin.alt_m };
// A sphere's degrees: metres off the cockpit's ellipsoidal frame by 0.3 %, well inside the checks.
const latOf = (n) => origin.lat + n / 111320, lonOf = (e) => origin.lon + e / (111320 * Math.cos(origin.lat * Math.PI / 180));
const tick = setInterval(() => {
  north += 2;
  send(make(minimal.Heartbeat, { type: 1, autopilot: 3, baseMode: 217, customMode: mode, systemStatus: 4, mavlinkVersion: 3 }));
  send(make(common.GlobalPositionInt, { timeBootMs: north * 50, lat: Math.round(latOf(north) * 1e7), lon: Math.round(lonOf(500) * 1e7),
    alt: Math.round((origin.alt + 40) * 1000), relativeAlt: 40000, vx: 2000, vy: 0, vz: 0, hdg: 0 }));
  send(make(common.Attitude, { timeBootMs: north * 50, roll: 0, pitch: 0.05, yaw: 0, rollspeed: 0, pitchspeed: 0, yawspeed: 0 }));
  // The mission protocol's vehicle end, by hand: ask for each item in turn.
  for (const e of heard.splice(0)) {
    if (e.name === 'MISSION_COUNT') { mission.expected = e.msg.count; mission.items = []; }
    if (e.name === 'MISSION_ITEM_INT' && e.msg.seq === mission.items.length) mission.items.push(e.msg);
    if (e.name === 'COMMAND_LONG') {
      mission.commands = (mission.commands || []).concat([e.msg.command]);
      if (e.msg.command === 176) mode = e.msg._param2;
      send(make(common.CommandAck, { command: e.msg.command, result: 0, progress: 0, resultParam2: 0, targetSystem: 255, targetComponent: 190 }));
    }
    if (e.name === 'HEARTBEAT') mission.gcsHeartbeats = (mission.gcsHeartbeats || 0) + 1;
  }
  if (mission.expected > 0 && mission.items.length < mission.expected)
    send(make(common.MissionRequestInt, { seq: mission.items.length, targetSystem: 255, targetComponent: 190, missionType: 0 }));
  if (mission.expected > 0 && mission.items.length === mission.expected && !mission.acked) {
    mission.acked = true;
    send(make(common.MissionAck, { targetSystem: 255, targetComponent: 190, type: 0, missionType: 0, opaqueId: 0 }));
  }
}, 100);
const post = async (body) => (await fetch(`${base}/api/request`, { method: 'POST', body: JSON.stringify(body) })).json();
const state = async () => (await fetch(`${base}/api/state`)).json();
async function until(pred, ms, what) {
  const t0 = Date.now();
  while (Date.now() - t0 < ms) { if (await pred()) return true; await sleep(100); }
  check(false, `timed out (${ms} ms) waiting for ${what}`); return false;
}

try {
  await until(async () => { const s = await state(); return s.vehicle && s.vehicle.position; }, 10000, 'the cockpit to follow the vehicle');
  const s = await state();
  check(s.vehicle.system_id === 7 && !s.vehicle.mavoid, `followed as a standard vehicle: ${JSON.stringify(s.vehicle).slice(0, 200)}`);
  check(Math.abs(s.vehicle.position[1] - 500) < 5 && Math.abs(s.vehicle.position[2] - 40) < 2, `its position in the local frame: ${s.vehicle.position}`);

  // A plan made on the page, uploaded with the standard protocol.
  const plan = await post({ op: 'plan', goal: [900, 700] });
  check(plan.ok, `plan: ${JSON.stringify(plan).slice(0, 200)}`);
  check((await post({ op: 'upload' })).ok, 'upload sent');
  await until(async () => mission.acked, 10000, 'the vehicle to receive every item');
  check(mission.items.length === plan.waypoints.length - 1, `items: ${mission.items.length} for ${plan.waypoints.length} waypoints`);
  const last = mission.items[mission.items.length - 1], goal = plan.waypoints[plan.waypoints.length - 1];
  check(last && last.command === 16 && last.frame === 6 && Math.abs(last.x * 1e-7 - latOf(goal[0])) < 5e-5, 'the last item is the goal, a NAV_WAYPOINT');
  check(mission.gcsHeartbeats > 0, 'the cockpit sends its heartbeat');

  // Standard commands reach it; the dialect's do not go to a vehicle that never announced it.
  check((await post({ op: 'loiter' })).ok, 'loiter sent');
  await until(async () => (mission.commands || []).includes(176), 5000, 'DO_SET_MODE at the vehicle');
  check((await post({ op: 'home' })).ok, 'home sent');
  await until(async () => (mission.commands || []).includes(20), 5000, 'RETURN_TO_LAUNCH at the vehicle');
  const popup = await post({ op: 'popup', ahead_m: 200 });
  check(!popup.ok && /dialect/.test(popup.error), `the pop-up refused for a foreign vehicle: ${JSON.stringify(popup)}`);
  check(!(mission.commands || []).includes(52500), 'no dialect command was sent');

  // Abuse: garbage, a damaged frame, and a download answered with 65 535 items and then silence.
  socket.send(Buffer.from(Array.from({ length: 500 }, (_, k) => (k * 131) & 255)), udpPort, '127.0.0.1');
  const damaged = me.serialize(make(minimal.Heartbeat, { type: 1, autopilot: 3, mavlinkVersion: 3 }), 1);
  damaged[11] ^= 0x5a;
  socket.send(damaged, udpPort, '127.0.0.1');
  check((await post({ op: 'download' })).ok, 'download sent');
  await sleep(300);
  send(make(common.MissionCount, { count: 65535, targetSystem: 255, targetComponent: 190, missionType: 0, opaqueId: 0 }));
  await sleep(15000);
  const after = await state();
  check(!after.link.lost && after.vehicle.system_id === 7, 'the cockpit still follows the vehicle');
  check(badFrames === 0, `every frame from the cockpit checked: ${badFrames} bad`);
} catch (e) {
  check(false, `error: ${e.stack}`);
} finally {
  clearInterval(tick);
  socket.close();
  const c = await cockpit.exited;
  clearTimeout(hardStop);
  check(c.code === 0, `mavoid cockpit exited ${c.code}: ${c.out}`);
  check(existsSync(path.join(work, 'link.tlog')), 'the .tlog is in place');
  if (failures.length) { console.error(`cockpit_foreign_vehicle: ${failures.length} failures`); process.exit(1); }
  console.log('cockpit_foreign_vehicle: node-mavlink as a vehicle: followed, plan uploaded, standard commands taken, dialect refused, abuse survived');
}

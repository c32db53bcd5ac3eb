// node-mavlink as an independent ground station against `mavoid sim` over UDP on loopback:
// the vehicle is seen (HEARTBEAT of a fixed wing, mavoid's dialect announced), its telemetry
// decodes at its rates, the mission downloads, a new one uploads and downloads back as sent,
// commands are taken (loiter, mission start) and refused (a bad pop-up, an unknown command)
// with the right results, and garbage and damaged frames leave the link working. Bounded: every
// wait has a timeout, the simulator a --duration.
// Usage: node ground_station.mjs MAVOID SOURCE_DIR OUT_DIR
import { createRequire } from 'node:module';
import { spawn } from 'node:child_process';
import dgram from 'node:dgram';
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, 'package.json'));
const [mavoid, sourceDir, outDir] = process.argv.slice(2);
const { MavLinkProtocolV2, x25crc, minimal, standard, common } = require('node-mavlink');
const { loadDialect } = await import('./dialect.mjs');
const dialect = loadDialect(path.join(sourceDir, 'src/link/dialect/mavoid.xml'));
const registry = { ...minimal.REGISTRY, ...standard.REGISTRY, ...common.REGISTRY, ...dialect.REGISTRY };

const failures = [];
const check = (ok, what) => { if (!ok) { failures.push(what); console.error('FAIL', what); } };

// --- the link -------------------------------------------------------------------------------
const socket = dgram.createSocket('udp4');
await new Promise((resolve) => socket.bind(0, '127.0.0.1', resolve));
const port = socket.address().port;
let vehicle = null;  // {address, port} of the simulator's socket, once heard
const heard = [];    // {name, msg, sys, comp, t, n}
let arrivals = 0;    // messages heard so far: the next one's n
const waiters = [];
let badFrames = 0;
socket.on('message', (buf, rinfo) => {
  vehicle = { address: rinfo.address, port: rinfo.port };
  // Frame the datagram ourselves (node-mavlink's splitter is not a counter): MAVLink 2 only.
  let i = 0;
  while (i < buf.length) {
    if (buf[i] !== 0xfd) { badFrames++; break; }
    const len = buf[i + 1];
    const frame = buf.subarray(i, i + 12 + len);
    const id = frame.readUIntLE(7, 3);
    const clazz = registry[id];
    if (!clazz || frame.readUInt16LE(10 + len) !== x25crc(frame, 1, 2, clazz.MAGIC_NUMBER)) { badFrames++; i += 12 + len; continue; }
    const msg = new MavLinkProtocolV2().data(frame.subarray(10, 10 + len), clazz);
    // n: the order of arrival. A reply is one heard after its request was sent, by this count, not
    // by the clock: two messages in the same millisecond would otherwise pass for each other's.
    const entry = { name: clazz.MSG_NAME, msg, sys: frame[5], comp: frame[6], t: Date.now(), n: arrivals++ };
    heard.push(entry);
    for (const w of [...waiters]) if (w.pred(entry)) { waiters.splice(waiters.indexOf(w), 1); w.resolve(entry); }
    i += 12 + len;
  }
});
function waitFor(pred, timeoutMs, what) {
  const found = heard.find((e) => e.t >= (waitFor.since || 0) && pred(e));
  if (found) return Promise.resolve(found);
  return new Promise((resolve) => {
    const w = { pred, resolve: (e) => { clearTimeout(timer); resolve(e); } };
    const timer = setTimeout(() => {
      const k = waiters.indexOf(w);
      if (k >= 0) { waiters.splice(k, 1); check(false, `timed out waiting for ${what}`); resolve(null); }
    }, timeoutMs);
    waiters.push(w);
  });
}
const gcs = new MavLinkProtocolV2(255, 190);
let seq = 0;
function send(msg) {
  const buf = gcs.serialize(msg, seq++ & 255);
  socket.send(buf, vehicle.port, vehicle.address);
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
function make(clazz, fields) {  // every field set: node-mavlink's defaults are traps
  const m = new clazz();
  for (const f of clazz.FIELDS) m[f.name] = f.type.startsWith('char') ? '' : f.length ? new Array(f.length).fill(0) : f.type.endsWith('64_t') ? 0n : 0;
  Object.assign(m, fields);
  return m;
}
async function command(cmd, params = [], what = `command ${cmd}`) {
  const since = arrivals;
  const c = make(common.CommandLong, { targetSystem: 1, targetComponent: 1, command: cmd, confirmation: 0 });
  params.forEach((p, k) => { c[`_param${k + 1}`] = p; });
  send(c);
  const ack = await waitFor((e) => e.n >= since && e.name === 'COMMAND_ACK' && e.msg.command === cmd, 3000, `COMMAND_ACK for ${what}`);
  return ack ? ack.msg.result : null;
}

// --- the simulator ------------------------------------------------------------------------
// Fig. 10's open field with its pop-up building: the link is under test here, not the city.
const sim = spawn(mavoid, ['sim', '--scenario', path.join(sourceDir, 'scenarios/fig10.yaml'),
  '--mavlink', `udpout:127.0.0.1:${port}`, '--speed', '4', '--duration', '20', '--out', outDir, '--force'],
  { stdio: ['ignore', 'pipe', 'pipe'] });
let simOut = '';
sim.stdout.on('data', (d) => { simOut += d; });
sim.stderr.on('data', (d) => { simOut += d; });
const exited = new Promise((resolve) => sim.on('exit', (code) => resolve(code)));
const hardStop = setTimeout(() => { check(false, 'the whole test took more than 120 s'); sim.kill('SIGKILL'); }, 120000);

try {
  // 1. The vehicle: a fixed wing, MAVLink 2, announcing mavoid's dialect.
  const hb = await waitFor((e) => e.name === 'HEARTBEAT', 60000, 'the first HEARTBEAT');
  if (!hb) throw new Error('no vehicle');
  check(hb.msg.type === 1 && hb.msg.mavlinkVersion === 3 && hb.sys === 1, `HEARTBEAT: ${JSON.stringify({ type: hb.msg.type, v: hb.msg.mavlinkVersion, sys: hb.sys })}`);
  const announced = await waitFor((e) => e.name === 'MAVOID_VEHICLE', 3000, 'MAVOID_VEHICLE');
  check(announced && announced.msg.simulated === 1 && announced.msg.dialectVersion >= 1, 'MAVOID_VEHICLE says simulated');
  // A ground station's own heartbeat, as QGroundControl sends.
  send(make(minimal.Heartbeat, { type: 6, autopilot: 8, baseMode: 0, customMode: 0, systemStatus: 4, mavlinkVersion: 3 }));

  // 2. Telemetry: positions at 10 Hz of wall time, near the origin, about 50 m above home.
  const t0 = Date.now();
  await sleep(3000);
  const positions = heard.filter((e) => e.name === 'GLOBAL_POSITION_INT' && e.t >= t0);
  check(positions.length >= 24, `GLOBAL_POSITION_INT: ${positions.length} in 3 s`);
  const p = positions[positions.length - 1].msg;
  const origin = announced ? [announced.msg.originLat, announced.msg.originLon] : [0, 0];
  check(Math.abs(p.lat * 1e-7 - origin[0]) < 0.02 && Math.abs(p.lon * 1e-7 - origin[1]) < 0.02, `position near the origin: ${p.lat} ${p.lon}`);
  check(Math.abs(p.relativeAlt / 1000 - 40) < 10, `relative altitude ${p.relativeAlt / 1000} m (fig10 flies at 40 m)`);
  for (const name of ['ATTITUDE', 'VFR_HUD', 'SYS_STATUS', 'GPS_RAW_INT', 'MISSION_CURRENT', 'DISTANCE_SENSOR'])
    check(heard.some((e) => e.name === name), `${name} heard`);

  // 3. The mission, downloaded.
  async function download() {
    const since = arrivals;
    send(make(common.MissionRequestList, { targetSystem: 1, targetComponent: 1, missionType: 0 }));
    const count = await waitFor((e) => e.n >= since && e.name === 'MISSION_COUNT', 3000, 'MISSION_COUNT');
    if (!count) return null;
    const items = [];
    for (let s = 0; s < count.msg.count; s++) {
      const asked = arrivals;
      send(make(common.MissionRequestInt, { targetSystem: 1, targetComponent: 1, seq: s, missionType: 0 }));
      const item = await waitFor((e) => e.n >= asked && e.name === 'MISSION_ITEM_INT' && e.msg.seq === s, 3000, `MISSION_ITEM_INT ${s}`);
      if (!item) return null;
      items.push(item.msg);
    }
    send(make(common.MissionAck, { targetSystem: 1, targetComponent: 1, type: 0, missionType: 0 }));
    return items;
  }
  const mission = await download();
  check(mission && mission.length >= 1, `downloaded ${mission && mission.length} items`);
  check(mission && mission.every((it) => it.command === 16 && it.frame === 6), 'items are NAV_WAYPOINT in GLOBAL_RELATIVE_ALT_INT');

  // 4. A new mission uploaded: the mission's last item, then 300 m east of it at 10 m more;
  // it downloads back as sent.
  if (mission) {
    const last = mission[mission.length - 1];
    const east = Math.round(300 / (111320 * Math.cos(last.x * 1e-7 * Math.PI / 180)) * 1e7);
    const upload = [[last.x, last.y, last.z], [last.x, last.y + east, last.z + 10]].map(([x, y, z], k) => make(common.MissionItemInt, {
      targetSystem: 1, targetComponent: 1, seq: k, frame: 6, command: 16, current: 0, autocontinue: 1,
      _param1: 0, _param2: 0, _param3: 0, _param4: 0, x, y, z, missionType: 0 }));
    const since = arrivals;
    send(make(common.MissionCount, { targetSystem: 1, targetComponent: 1, count: upload.length, missionType: 0, opaqueId: 0 }));
    for (let s = 0; s < upload.length; s++) {
      const req = await waitFor((e) => e.n >= since && e.name === 'MISSION_REQUEST_INT' && e.msg.seq === s, 3000, `MISSION_REQUEST_INT ${s}`);
      if (!req) break;
      send(upload[s]);
    }
    const ack = await waitFor((e) => e.n >= since && e.name === 'MISSION_ACK', 3000, 'MISSION_ACK of the upload');
    check(ack && ack.msg.type === 0, `upload accepted: ${ack && ack.msg.type}`);
    const back = await download();
    check(back && back.length === upload.length && back.every((it, k) => it.x === upload[k].x && it.y === upload[k].y &&
      Math.abs(it.z - upload[k].z) < 0.01), 'the uploaded mission downloads as sent');
  }

  // 5. Commands.
  check(await command(176, [1, 1], 'loiter') === 0, 'DO_SET_MODE loiter accepted');
  const loitering = await waitFor((e) => e.name === 'HEARTBEAT' && e.msg.customMode === 1, 3000, 'a HEARTBEAT in loiter');
  check(loitering !== null, 'the heartbeat shows loiter');
  check(await command(300, [0, 0], 'mission start') === 0, 'MISSION_START accepted');
  check(await command(52500, [0, 0, -1, 20, 50], 'a bad pop-up') === 2, 'a pop-up with a negative width is denied');
  check(await command(4242, [], 'an unknown command') === 3, 'an unknown command is unsupported');
  // AUTOPILOT_VERSION, asked both ways (QGroundControl asks it first), decoded by node-mavlink.
  for (const [cmd, params] of [[520, [1]], [512, [148]]]) {
    const since = arrivals;
    check(await command(cmd, params, `AUTOPILOT_VERSION by ${cmd}`) === 0, `${cmd} for AUTOPILOT_VERSION accepted`);
    const v = await waitFor((e) => e.n >= since && e.name === 'AUTOPILOT_VERSION', 3000, `AUTOPILOT_VERSION after ${cmd}`);
    const caps = v ? BigInt(v.msg.capabilities) : 0n;
    check((caps & 8192n) !== 0n && (caps & 4n) !== 0n, `capabilities MAVLink 2 and MISSION_INT: ${caps}`);
    check(v && (v.msg.flightSwVersion & 0xff) === 255 && (BigInt(v.msg.uid) & 0xffn) === 1n, 'a release version and the system id in the uid');
  }

  // 6. Garbage, a damaged frame and a truncated one: the link goes on answering.
  socket.send(Buffer.from([0xfd, 0x09, 0x00, 0x00, 0x01, 0xff, 0xbe, 0x00, 0x00]), vehicle.port, vehicle.address);
  const damaged = gcs.serialize(make(common.CommandLong, { targetSystem: 1, targetComponent: 1, command: 20 }), 99);
  damaged[12] ^= 0xff;
  socket.send(damaged, vehicle.port, vehicle.address);
  socket.send(Buffer.from(Array.from({ length: 300 }, (_, k) => (k * 37) & 255)), vehicle.port, vehicle.address);
  check(await command(512, [0], 'request HEARTBEAT') === 0, 'the link answers after garbage');
  // Still auto (custom mode 0), not returning (2); the modes as they went and the acks are
  // printed with a failure.
  const beats = heard.filter((e) => e.name === 'HEARTBEAT');
  const last = beats[beats.length - 1];
  const modes = beats.map((e) => e.msg.customMode).filter((m, k, a) => k === 0 || m !== a[k - 1]).join(' > ');
  const acks = heard.filter((e) => e.name === 'COMMAND_ACK').map((e) => `${e.msg.command}:${e.msg.result}`).join(' ');
  check(last && last.msg.customMode === 0, `the damaged RTL was not acted on, still auto (mode ${last && last.msg.customMode}; modes ${modes}; acks ${acks})`);
  check(badFrames === 0, `every frame from the vehicle checked: ${badFrames} bad`);
} catch (e) {
  check(false, `error: ${e.stack}`);
} finally {
  const code = await exited;
  clearTimeout(hardStop);
  socket.close();
  check(code === 0, `mavoid sim exited with ${code}:\n${simOut}`);
  check(existsSync(path.join(outDir, 'summary.json')), 'the flight wrote its summary');
  if (existsSync(path.join(outDir, 'summary.json'))) {
    const s = JSON.parse(readFileSync(path.join(outDir, 'summary.json'), 'utf8'));
    check(s.end_reason === 'duration' || s.end_reason === 'collision', `end_reason ${s.end_reason}`);
  }
  if (failures.length) {
    const texts = heard.filter((e) => e.name === 'STATUSTEXT').map((e) => e.msg.text);
    console.error(`ground_station: ${failures.length} failures; the vehicle said: ${JSON.stringify(texts)}\n${simOut}`);
    process.exit(1);
  }
  console.log(`ground_station: node-mavlink flew mavoid sim: ${heard.length} messages decoded, mission down, up and down again, commands taken and refused, garbage survived`);
}

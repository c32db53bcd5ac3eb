// Benchmark: mavoid's MAVLink codec (bench/link_bench.cpp) beside node-mavlink, in one run, on
// the same telemetry mix (HEARTBEAT, GLOBAL_POSITION_INT, ATTITUDE, VFR_HUD, DISTANCE_SENSOR in
// turn, 10 000 frames, the same formulas on both sides: the streams come out the same length).
// node-mavlink goes its own documented way: protocol.serialize to encode, its splitter and
// parser streams to split, protocol.data to decode. Messages are built before timing on both
// sides; node gets a warm-up pass. Medians of 7 runs each; the table and the JSON go to stdout. Usage: node codec_bench.mjs path/to/mavoid_bench_link
import { createRequire } from 'node:module';
import { spawnSync } from 'node:child_process';
import { Readable } from 'node:stream';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, 'package.json'));
const [benchTool] = process.argv.slice(2);
if (!benchTool) { console.error('usage: node codec_bench.mjs MAVOID_BENCH_LINK'); process.exit(2); }
let mavlink;
try {
  mavlink = require('node-mavlink');
} catch {
  console.error(`codec_bench: node-mavlink is not installed in ${here}; run scripts/install-node-test-deps.sh`);
  process.exit(1);
}
const { MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, minimal, common } = mavlink;
const kFrames = 10000, kRuns = 7;

// Frame i of the mix, every field set (node-mavlink's defaults are not the C library's).
function mixMessage(i) {
  const ms = i * 20;
  switch (i % 5) {
    case 0: return Object.assign(new minimal.Heartbeat(), { type: 1, autopilot: 8, baseMode: 0x99, customMode: i % 3, systemStatus: 4, mavlinkVersion: 3 });
    case 1: return Object.assign(new common.GlobalPositionInt(), { timeBootMs: ms, lat: 473977420 + i * 13, lon: 85455940 - i * 7,
      alt: 538000 + (i % 1000), relativeAlt: 50000 + (i % 500), vx: 2000 - (i % 400), vy: (i % 300) - 150, vz: (i % 50) - 25, hdg: (i * 37) % 36000 });
    case 2: return Object.assign(new common.Attitude(), { timeBootMs: ms, roll: 0.5 * Math.sin(0.01 * i), pitch: 0.1 * Math.cos(0.01 * i),
      yaw: (0.003 * i) % 6.28, rollspeed: 0.01 * Math.cos(0.01 * i), pitchspeed: 0.002, yawspeed: 0.05 });
    case 3: return Object.assign(new common.VfrHud(), { airspeed: 20 + 0.001 * (i % 1000), groundspeed: 19 + 0.002 * (i % 1000),
      alt: 538 + 0.01 * (i % 100), climb: 0.1, heading: (i * 7) % 360, throttle: 40 + (i % 20) });
    default: return Object.assign(new common.DistanceSensor(), { timeBootMs: ms, minDistance: 10, maxDistance: 65400,
      currentDistance: 500 + ((i * 11) % 60000), type: 0, id: 0, orientation: 0, covariance: 0, horizontalFov: 0, verticalFov: 0,
      quaternion: [0, 0, 0, 0], signalQuality: 0 });
  }
}
const messages = Array.from({ length: kFrames }, (_, i) => mixMessage(i));
const registry = { ...minimal.REGISTRY, ...common.REGISTRY };
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };
const ms = (t0) => Number(process.hrtime.bigint() - t0) / 1e6;

// The messages are built before the clock starts, on both sides: encoding is what is timed.
const protocol = new MavLinkProtocolV2(1, 1);
function encodeOnce() {
  const buffers = new Array(kFrames);
  const t0 = process.hrtime.bigint();
  for (let i = 0; i < kFrames; i++) buffers[i] = protocol.serialize(messages[i], i & 0xff);
  const took = ms(t0);
  return { ms: took, stream: Buffer.concat(buffers) };
}
async function splitOnce(stream, decode) {
  const t0 = process.hrtime.bigint();
  const chunks = [];
  for (let at = 0; at < stream.length; at += 4096) chunks.push(stream.subarray(at, at + 4096));
  let frames = 0;
  await new Promise((resolve, reject) => {
    const parser = Readable.from(chunks).pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser());
    parser.on('data', (packet) => {
      frames++;
      if (decode) packet.protocol.data(packet.payload, registry[packet.header.msgid]);
    });
    parser.on('end', resolve);
    parser.on('error', reject);
  });
  if (frames !== kFrames) throw new Error(`node-mavlink split ${frames} of ${kFrames} frames`);
  return ms(t0);
}

const encodeRuns = [], splitRuns = [], decodeRuns = [];
let stream;
// A first pass of each, untimed, so that node's JIT has compiled them (the C++ side's
// repetitions are warm too).
stream = encodeOnce().stream;
await splitOnce(stream, true);
for (let r = 0; r < kRuns; r++) { const e = encodeOnce(); encodeRuns.push(e.ms); stream = e.stream; }
for (let r = 0; r < kRuns; r++) splitRuns.push(await splitOnce(stream, false));
for (let r = 0; r < kRuns; r++) decodeRuns.push(await splitOnce(stream, true));

const cpp = spawnSync(benchTool, [`--benchmark_repetitions=${kRuns}`, '--benchmark_report_aggregates_only=true', '--benchmark_format=json'],
  { encoding: 'utf8', maxBuffer: 1 << 26 });
if (cpp.status !== 0) { console.error(`codec_bench: ${benchTool} failed: ${cpp.stderr}`); process.exit(1); }
const report = JSON.parse(cpp.stdout);
const cppMedian = (name) => {
  const b = report.benchmarks.find((x) => x.run_name === name && x.aggregate_name === 'median');
  return { ms: b.real_time, streamBytes: b.stream_bytes };
};
const rows = [
  ['encode', cppMedian('encode_mix').ms, median(encodeRuns)],
  ['split from a byte stream', cppMedian('split_mix').ms, median(splitRuns)],
  ['split and decode', cppMedian('split_and_decode_mix').ms, median(decodeRuns)],
];
const cppBytes = cppMedian('split_mix').streamBytes;
if (cppBytes !== stream.length) console.error(`codec_bench: note: the streams differ in length (C++ ${cppBytes} B, node ${stream.length} B)`);
console.log(`MAVLink codec, ${kFrames} frames of the telemetry mix (${stream.length} B), medians of ${kRuns} runs:\n`);
console.log('| step | mavoid (C++), ms | frames per s | node-mavlink 2.3.0, ms | frames per s | ratio |');
console.log('|---|---|---|---|---|---|');
const rate = (t) => `${((kFrames / t) * 1000 / 1e6).toFixed(2)} M`;
for (const [step, a, b] of rows) console.log(`| ${step} | ${a.toFixed(2)} | ${rate(a)} | ${b.toFixed(1)} | ${rate(b)} | ${(b / a).toFixed(0)}x |`);
console.log('\n' + JSON.stringify({ frames: kFrames, stream_bytes: stream.length, rows: rows.map(([step, cpp_ms, node_ms]) => ({ step, cpp_ms, node_ms })) }));

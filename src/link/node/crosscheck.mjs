// mavoid's MAVLink codec (C++, through the mavlink_vectors tool) against node-mavlink, an
// independent implementation generated from the official XML, in both directions:
//  1. layout: every message's id, name, lengths, CRC_EXTRA and fields in wire order agree;
//     mavoid's dialect is generated from src/link/dialect/mavoid.xml by mavlink-mappings-gen,
//     so the XML and the C++ definitions are checked against each other;
//  2. bytes: random messages of every kind over many seeds, encoded by both, byte for byte;
//  3. decoding: node's frames decoded by the C++ parser, and the C++ frames decoded (and their
//     checksums verified) by node-mavlink, give back the values sent.
// Usage: node crosscheck.mjs path/to/mavlink_vectors path/to/mavoid.xml
import { createRequire } from 'node:module';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, 'package.json'));
const [vectorsTool, dialectXml] = process.argv.slice(2);
if (!vectorsTool || !dialectXml) {
  console.error('usage: node crosscheck.mjs MAVLINK_VECTORS DIALECT_XML');
  process.exit(2);
}
let mavlink;
try {
  mavlink = require('node-mavlink');
} catch {
  console.error(`crosscheck: node-mavlink is not installed in ${here}; run scripts/install-node-test-deps.sh`);
  process.exit(1);
}
const { MavLinkProtocolV2, x25crc, minimal, common, standard } = mavlink;
const { loadDialect } = await import('./dialect.mjs');

const failures = [];
const fail = (what) => { if (failures.length < 50) console.error('MISMATCH', what); failures.push(what); };

const dialect = loadDialect(dialectXml);
const registry = { ...minimal.REGISTRY, ...standard.REGISTRY, ...common.REGISTRY, ...dialect.REGISTRY };

// --- the C++ side ---------------------------------------------------------------------------
function tool(mode, lines) {
  const r = spawnSync(vectorsTool, [mode], { input: lines.join('\n') + '\n', encoding: 'utf8', maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`mavlink_vectors ${mode} failed: ${r.stderr}`);
  return r.stdout.split('\n').filter((l) => l.length > 0).map((l) => JSON.parse(l));
}
const layout = tool('layout', [''])[0];

// --- 1. layout ------------------------------------------------------------------------------
const baseType = (t) => t.replace('_mavlink_version', '').replace('[]', '');
for (const m of layout) {
  const clazz = registry[m.id];
  if (!clazz) { fail(`${m.name} (${m.id}) is not in node-mavlink or the dialect's XML`); continue; }
  if (clazz.MSG_NAME !== m.name) fail(`${m.id}: name ${m.name} vs ${clazz.MSG_NAME}`);
  if (clazz.MAGIC_NUMBER !== m.crc_extra) fail(`${m.name}: CRC_EXTRA ${m.crc_extra} vs ${clazz.MAGIC_NUMBER}`);
  if (clazz.PAYLOAD_LENGTH !== m.total_bytes) fail(`${m.name}: length ${m.total_bytes} vs ${clazz.PAYLOAD_LENGTH}`);
  if (clazz.FIELDS.length !== m.fields.length) { fail(`${m.name}: ${m.fields.length} fields vs ${clazz.FIELDS.length}`); continue; }
  m.fields.forEach((f, i) => {
    const g = clazz.FIELDS[i];
    const same = g.source === f.name && baseType(g.type) === f.type && (g.length || 0) === f.array_length &&
      g.offset === f.offset && Boolean(g.extension) === f.extension;
    if (!same) fail(`${m.name}.${f.name}: ${JSON.stringify(f)} vs ${g.source} ${g.type}[${g.length}] at ${g.offset}${g.extension ? ' ext' : ''}`);
  });
}
for (const id of Object.keys(dialect.REGISTRY)) {
  if (!layout.some((m) => m.id === Number(id))) fail(`dialect message ${id} (${dialect.REGISTRY[id].MSG_NAME}) has no C++ definition`);
}

if (failures.length > 0) {
  console.error(`crosscheck: ${failures.length} layout mismatches; values not compared`);
  process.exit(1);
}

// --- 2 and 3. random messages both ways ------------------------------------------------------
function mulberry32(seed) {
  return () => {
    seed = (seed + 0x6D2B79F5) | 0;
    let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
const INT_RANGE = { int8_t: [-128, 127], uint8_t: [0, 255], int16_t: [-32768, 32767], uint16_t: [0, 65535],
  int32_t: [-2147483648, 2147483647], uint32_t: [0, 4294967295] };

function randomScalar(type, rnd) {
  if (rnd() < 0.25) return type.endsWith('64_t') ? 0n : 0;  // zeros, so that truncation is exercised
  if (type === 'float') return Math.fround((rnd() - 0.5) * 2e6);
  if (type === 'double') return (rnd() - 0.5) * 2e9 + rnd();
  if (type === 'uint64_t') return (BigInt(Math.floor(rnd() * 2 ** 32)) << 32n) | BigInt(Math.floor(rnd() * 2 ** 32));
  if (type === 'int64_t') return BigInt.asIntN(64, (BigInt(Math.floor(rnd() * 2 ** 32)) << 32n) | BigInt(Math.floor(rnd() * 2 ** 32)));
  const [lo, hi] = INT_RANGE[type];
  return lo + Math.floor(rnd() * (hi - lo + 1));
}
function randomValue(field, rnd) {
  const type = baseType(field.type);
  if (type === 'char') {
    const n = Math.floor(rnd() * (field.length + 1));
    let s = '';
    for (let i = 0; i < n; i++) s += String.fromCharCode(32 + Math.floor(rnd() * 95));
    return s;
  }
  if (field.length) return Array.from({ length: field.length }, () => randomScalar(type, rnd));
  return randomScalar(type, rnd);
}
const toCpp = (v) => (typeof v === 'bigint' ? v.toString() : Array.isArray(v) ? v.map(toCpp) : v);
const same = (a, b) => {
  if (Array.isArray(a)) return Array.isArray(b) && a.length === b.length && a.every((x, i) => same(x, b[i]));
  if (typeof a === 'bigint' || typeof b === 'bigint') return BigInt(a) === BigInt(b);
  return a === b;
};

const SEEDS = 20, PER_SEED = 5;
let compared = 0, allZero = 0;
for (let seed = 1; seed <= SEEDS; seed++) {
  const rnd = mulberry32(seed);
  const cases = [];
  for (const m of layout) {
    const clazz = registry[m.id];
    if (!clazz) continue;
    for (let k = 0; k < PER_SEED; k++) {
      const values = {};
      const zero = rnd() < 0.05;  // now and then an all-zero message
      for (const f of clazz.FIELDS) {
        const v = randomValue(f, rnd);
        values[f.source] = zero ? (typeof v === 'bigint' ? 0n : typeof v === 'string' ? '' : Array.isArray(v) ? v.map((x) => (typeof x === 'bigint' ? 0n : 0)) : 0) : v;
      }
      const header = { sequence: Math.floor(rnd() * 256), system_id: 1 + Math.floor(rnd() * 254), component_id: Math.floor(rnd() * 256) };
      cases.push({ m, clazz, values, header });
    }
  }
  // Node encodes; the expected bytes for an all-zero payload are the C library's (one zero byte
  // kept), where node-mavlink sends none.
  const nodeFrames = cases.map(({ clazz, values, header }) => {
    const msg = new clazz();
    for (const f of clazz.FIELDS) msg[f.name] = values[f.source];
    let buf = new MavLinkProtocolV2(header.system_id, header.component_id).serialize(msg, header.sequence);
    if (buf[1] === 0) {
      allZero++;
      const fixed = Buffer.alloc(10 + 1 + 2);
      buf.copy(fixed, 0, 0, 10);
      fixed[1] = 1;
      fixed.writeUInt16LE(x25crc(fixed, 1, 2, clazz.MAGIC_NUMBER), 11);
      buf = fixed;
    }
    return buf;
  });
  const cppFrames = tool('encode', cases.map(({ m, values, header }) => JSON.stringify({
    name: m.name, header, fields: Object.fromEntries(Object.entries(values).map(([k, v]) => [k, toCpp(v)])),
  })));
  cases.forEach((c, i) => {
    compared++;
    const ours = cppFrames[i].hex, theirs = nodeFrames[i].toString('hex');
    if (ours !== theirs) fail(`seed ${seed} ${c.m.name}: bytes\n  ours   ${ours}\n  node   ${theirs}`);
    // node-mavlink decodes ours and verifies its checksum.
    const buf = Buffer.from(ours, 'hex');
    const len = buf[1];
    if (buf.readUInt16LE(10 + len) !== x25crc(buf, 1, 2, c.clazz.MAGIC_NUMBER)) fail(`seed ${seed} ${c.m.name}: node rejects our checksum`);
    const decoded = new MavLinkProtocolV2().data(buf.subarray(10, 10 + len), c.clazz);
    for (const f of c.clazz.FIELDS) {
      if (!same(c.values[f.source], decoded[f.name])) fail(`seed ${seed} ${c.m.name}.${f.source}: node reads ${decoded[f.name]} from ours, sent ${c.values[f.source]}`);
    }
  });
  // The C++ parser reads node's frames, all in one stream.
  const stream = Buffer.concat(nodeFrames).toString('hex');
  const back = tool('decode', [JSON.stringify({ hex: stream })]);
  const counts = back.pop().counts;
  if (counts.frames !== cases.length || counts.bad_checksum !== 0 || counts.bytes_skipped !== 0) fail(`seed ${seed}: parser counts ${JSON.stringify(counts)} for ${cases.length} frames`);
  back.forEach((d, i) => {
    const c = cases[i];
    if (!c || d.name !== c.m.name) { fail(`seed ${seed} frame ${i}: ${d.name} vs ${c && c.m.name}`); return; }
    if (d.header.sequence !== c.header.sequence || d.header.system_id !== c.header.system_id || d.header.component_id !== c.header.component_id) fail(`seed ${seed} ${c.m.name}: header ${JSON.stringify(d.header)}`);
    for (const f of c.clazz.FIELDS) {
      const sent = c.values[f.source];
      const got = d.fields[f.source];
      const ok = typeof sent === 'bigint' ? BigInt(got) === sent : same(sent, got);
      if (!ok) fail(`seed ${seed} ${c.m.name}.${f.source}: ours reads ${JSON.stringify(got)} from node, sent ${toCpp(sent)}`);
    }
  });
}

if (failures.length > 0) {
  console.error(`crosscheck: ${failures.length} mismatches`);
  process.exit(1);
}
console.log(`crosscheck: ${layout.length} messages agree in layout and CRC_EXTRA; ${compared} random frames over ${SEEDS} seeds ` +
  `agree byte for byte and decode both ways (${allZero} all-zero payloads, where node-mavlink sends 0 bytes and the C library 1)`);

// mavoid cockpit against mavoid sim on loopback, through the cockpit's HTTP side as a page
// uses it: the world and live state at 10 Hz over server-sent events; a plan made, uploaded
// and taken by the vehicle; a pop-up dropped ahead of the aircraft that it then avoids
// (checked in the simulator's own events); bad, oversized and path-traversing requests refused
// while it goes on working; 50 event streams at once, some cut mid-stream; the .tlog in place
// at the end. Bounded: every wait has a timeout, both programs a --duration.
// Usage: node cockpit_live.mjs MAVOID SOURCE_DIR WORK_DIR
import { existsSync, readFileSync, rmSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { checker, freePort, run, sleep, stream as sharedStream } from './harness.mjs';

const [mavoid, sourceDir, work] = process.argv.slice(2);
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const { failures, check } = checker();

const udpPort = await freePort('udp'), httpPort = await freePort('tcp');
const base = `http://127.0.0.1:${httpPort}`;
const scenario = path.join(sourceDir, 'scenarios/fig10.yaml');
const tlog = path.join(work, 'link.tlog');

const cockpit = run(mavoid, ['cockpit', '--scenario', scenario, '--mavlink', `udpin:127.0.0.1:${udpPort}`, '--http', `127.0.0.1:${httpPort}`,
  '--tlog', tlog, '--duration', '45']);
await sleep(800);
const sim = run(mavoid, ['sim', '--scenario', scenario, '--mavlink', `udpout:127.0.0.1:${udpPort}`, '--speed', '2', '--duration', '40',
  '--out', path.join(work, 'sim'), '--force']);
const hardStop = setTimeout(() => { check(false, 'the test took more than 150 s'); cockpit.p.kill('SIGKILL'); sim.p.kill('SIGKILL'); }, 150000);

const stream = (onEvent) => sharedStream(base, onEvent);
async function post(body, raw) {
  const r = await fetch(`${base}/api/request`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: raw !== undefined ? raw : JSON.stringify(body) });
  let json = null;
  try { json = await r.json(); } catch { /* not JSON */ }
  return { status: r.status, json };
}
async function until(pred, ms, what) {
  const t0 = Date.now();
  while (Date.now() - t0 < ms) { if (pred()) return true; await sleep(100); }
  check(false, `timed out (${ms} ms) waiting for ${what}`);
  return false;
}

try {
  // The page and the world.
  const page = await (await fetch(`${base}/`)).text();
  check(page.includes('mavoid cockpit'), 'the page is served');
  const world = await (await fetch(`${base}/api/world`)).json();
  check(world.format === 'mavoid-world' && Array.isArray(world.buildings), 'the world is served');

  // Live state at 10 Hz.
  const events = [];
  const main = stream((type, data) => events.push({ type, data, at: Date.now() }));
  await until(() => events.some((e) => e.type === 'state' && e.data.vehicle && e.data.vehicle.position), 20000, 'a vehicle in the state');
  const t0 = Date.now();
  await sleep(3000);
  const states = events.filter((e) => e.type === 'state' && e.at >= t0);
  check(states.length >= 27, `state events: ${states.length} in 3 s`);
  check(states.every((e) => !e.data.link.lost), 'the link is up');
  check(events[0].type === 'history', 'a stream begins with the history');

  // A plan to a goal, uploaded, taken.
  const plan = await post({ op: 'plan', goal: [900, 650] });
  check(plan.status === 200 && plan.json.ok && plan.json.waypoints.length >= 2, `plan: ${JSON.stringify(plan.json).slice(0, 200)}`);
  const upload = await post({ op: 'upload' });
  check(upload.json && upload.json.ok, `upload: ${JSON.stringify(upload.json)}`);
  await until(() => events.some((e) => e.type === 'mission' && e.data.ok), 10000, 'the mission transfer');
  await until(() => events.some((e) => e.type === 'text' && /mission of \d+ items loaded/.test(e.data.text)), 5000, 'the vehicle saying it loaded the mission');

  // A pop-up on the planned path, half way along: seen and avoided.
  const [a, b] = [plan.json.waypoints[0], plan.json.waypoints[plan.json.waypoints.length - 1]];
  const on_path = [a[0] + 0.55 * (b[0] - a[0]), a[1] + 0.55 * (b[1] - a[1])];
  const popup = await post({ op: 'popup', at: on_path, size_m: 20, height_m: 120 });
  check(popup.json && popup.json.ok, `pop-up: ${JSON.stringify(popup.json)}`);
  await until(() => events.some((e) => e.type === 'command' && e.data.command === 52500 && e.data.accepted), 5000, 'the pop-up accepted');
  await until(() => events.some((e) => e.type === 'decision' && e.data.kind === 'avoid'), 30000, 'an avoidance decision');
  const decision = events.find((e) => e.type === 'decision');
  check(decision && decision.data.sides.length === decision.data.sides_weighed, 'the decision came with every side weighed');
  check(events.some((e) => e.type === 'beam'), 'beams');

  // Refused, and it goes on working.
  const bad = [
    [await post(null, '{not json'), 400, 'malformed JSON'],
    [await post({ op: 'warp' }), 422, 'an unknown op'],
    [await post({ op: 'plan', goal: [1e12, 0] }), 422, 'a goal off the map'],
    [await post({ op: 'popup', ahead_m: 'far' }), 422, 'a pop-up distance that is not a number'],
  ];
  for (const [r, status, what] of bad) check(r.status === status && (status === 400 || r.json.error), `${what}: ${r.status} ${JSON.stringify(r.json)}`);
  const big = await fetch(`${base}/api/request`, { method: 'POST', body: 'x'.repeat(200000) });
  check(big.status === 413, `an oversized request: ${big.status}`);
  for (const p of ['/../../etc/passwd', '/%2e%2e/%2e%2e/etc/passwd', '/app.js/../../x', '/no-such-file.js', '/.npmrc']) {
    const r = await fetch(`${base}${p}`);
    check(r.status === 404 || r.status === 400, `${p}: ${r.status}`);
  }

  // 50 streams at once for 4 s, ten of them cut after a second: each of the others gets the
  // state at 10 Hz from its first one on (opening 50 at once takes a moment).
  const seen = Array.from({ length: 50 }, () => ({ count: 0, first: 0, last: 0 }));
  const streams = seen.map((r) => stream((type) => {
    if (type !== 'state') return;
    const now = Date.now();
    if (r.count++ === 0) r.first = now;
    r.last = now;
  }));
  await sleep(1000);
  for (let k = 0; k < 10; k++) streams[k].stop();
  await sleep(3000);
  for (let k = 10; k < 50; k++) streams[k].stop();
  const rates = seen.slice(10).map((r) => (r.count > 1 ? ((r.count - 1) * 1000) / (r.last - r.first) : 0));
  check(rates.every((hz) => hz >= 8), `every one of 40 pages had the state at 10 Hz: ${rates.map((r) => r.toFixed(1)).join(',')}`);
  check(seen.slice(10).every((r) => r.last - r.first >= 1500), 'each of them for more than 1.5 s');
  const st = await (await fetch(`${base}/api/state`)).json();
  check(!st.link.lost, 'the link held under 50 pages');
  main.stop();
} catch (e) {
  check(false, `error: ${e.stack}`);
} finally {
  const [s, c] = [await sim.exited, await cockpit.exited];
  clearTimeout(hardStop);
  check(s.code === 0, `mavoid sim exited ${s.code}:\n${s.out}`);
  check(c.code === 0, `mavoid cockpit exited ${c.code}:\n${c.out}`);
  // The simulator's own record: the aircraft avoided the pop-up put in by the cockpit.
  const eventsFile = path.join(work, 'sim/events.jsonl');
  if (existsSync(eventsFile)) {
    const simEvents = readFileSync(eventsFile, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
    check(simEvents.some((e) => e.event === 'avoidance'), 'the simulator recorded an avoidance');
    check(!simEvents.some((e) => e.event === 'collision'), 'and no collision');
  } else check(false, 'the simulator wrote its events');
  check(existsSync(tlog) && !existsSync(`${tlog}.part`), 'the .tlog is in place');
  if (existsSync(tlog)) {
    const bytes = readFileSync(tlog);
    check(bytes.length > 1000 && bytes[8] === 0xfd, `the .tlog: ${bytes.length} bytes, a frame after the first timestamp`);
  }
  if (failures.length) { console.error(`cockpit_live: ${failures.length} failures`); process.exit(1); }
  console.log('cockpit_live: the cockpit flew mavoid sim: state at 10 Hz, plan, upload, pop-up avoided, bad requests refused, 50 pages, .tlog in place');
}

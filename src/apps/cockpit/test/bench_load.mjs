// Benchmark: the cockpit serving many pages at once on loopback while mavoid sim flies live,
// against the same flight with no page open, one event stream watching (the baseline, in the
// same run). For each number
// of pages: every page loads what a browser loads (the page, its script, three.js, the world,
// the history), then holds the event stream; the figures are the state events each page gets
// per second, the delay from the cockpit sending a state to a page reading it (sent_ms against
// the page's clock: one machine, one clock), and the simulator's own pace line (the wall clock
// stepping took, and how late its 5 ms ticks ran). The pages run in this one node process on
// the same two cores as the cockpit and the simulator, so they cost the machine more than 50
// browsers elsewhere would.
// Usage: node bench_load.mjs MAVOID SOURCE_DIR WORK_DIR [SECONDS [PAGES,PAGES,...]]
import { rmSync, mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { freePort, run, sleep, stream } from './harness.mjs';

const [mavoid, sourceDir, work, secondsArg, pagesArg] = process.argv.slice(2);
const seconds = Number(secondsArg || 20);
const pageCounts = (pagesArg || '0,50').split(',').map(Number);
// The cockpit's HTTP server holds a worker thread per open connection (72 in all): more pages
// than 60 would wait for one, and measure the pool, not the cockpit.
if (!(seconds >= 5 && seconds <= 600) || pageCounts.some((n) => !(n >= 0 && n <= 60)))
  { console.error('bench_load: SECONDS in [5, 600], PAGES each in [0, 60]'); process.exit(2); }
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const scenario = path.join(sourceDir, 'scenarios/paper-city-popups.yaml');
const quantile = (sorted, q) => (sorted.length ? sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))] : NaN);

async function once(pages) {
  const udpPort = await freePort('udp'), httpPort = await freePort('tcp');
  const base = `http://127.0.0.1:${httpPort}`;
  const cockpit = run(mavoid, ['cockpit', '--scenario', scenario, '--mavlink', `udpin:127.0.0.1:${udpPort}`, '--http', `127.0.0.1:${httpPort}`,
    '--tlog', '', '--duration', String(seconds + 30), '--quiet']);
  await sleep(800);
  const sim = run(mavoid, ['sim', '--scenario', scenario, '--anytime', '--max-iterations', '20000', '--time-limit', '10',
    '--mavlink', `udpout:127.0.0.1:${udpPort}`, '--duration', String(seconds + 4), '--out', path.join(work, `sim-${pages}`), '--force']);
  // One stream (the baseline's only one) watches from the start; the pages open once the
  // vehicle is heard flying (the simulator's live loop has begun), then load and listen.
  const delays = [], perPage = Array.from({ length: pages }, () => ({ states: 0, loadMs: 0, errors: 0 }));
  let flying = false;
  const watcher = stream(base, (type, data) => {
    if (type !== 'state') return;
    if (data.vehicle && data.vehicle.position) flying = true;
    if (flying && data.sent_ms) delays.push(Date.now() - data.sent_ms);
  });
  const waitFrom = Date.now();
  while (!flying && Date.now() - waitFrom < 60000) await sleep(100);
  if (!flying) { console.error('bench_load: the vehicle was never heard'); process.exit(1); }
  const streams = [];
  const t0 = Date.now();
  await Promise.all(perPage.map(async (p) => {
    const start = Date.now();
    try {
      for (const asset of ['/', '/app.js', '/style.css', '/three.module.min.js', '/api/world', '/api/history'])
        await (await fetch(base + asset)).arrayBuffer();
    } catch { p.errors++; }
    p.loadMs = Date.now() - start;
    streams.push(stream(base, (type, data) => {
      if (type === 'state') { p.states++; if (data.sent_ms) delays.push(Date.now() - data.sent_ms); }
      if (type === 'error') p.errors++;
    }));
  }));
  const opened = Date.now() - t0;
  const listenFrom = Date.now();
  for (const p of perPage) p.states = 0;
  await sleep(Math.max(1000, seconds * 1000 - (Date.now() - t0)));
  const listened = (Date.now() - listenFrom) / 1000;
  for (const s of streams) s.stop();
  watcher.stop();
  const [simOut, cockpitOut] = [await sim.exited, (cockpit.p.kill('SIGTERM'), await cockpit.exited)];
  const pace = /pace: ([\d.]+) s flown at ([\d.]+) x real time; stepping took ([\d.]+) ms.*?\((\d+) x real time spare\); (\d+) of (\d+) ticks more than 20 ms late, the latest ([\d.]+) ms/.exec(simOut.out);
  delays.sort((a, b) => a - b);
  const rates = perPage.map((p) => p.states / listened).sort((a, b) => a - b);
  const loads = perPage.map((p) => p.loadMs).sort((a, b) => a - b);
  return {
    pages, listened_s: listened, open_all_ms: opened,
    page_load_ms_median: quantile(loads, 0.5), page_load_ms_max: loads[loads.length - 1],
    states_per_s_per_page_min: rates[0], states_per_s_per_page_median: quantile(rates, 0.5),
    delay_ms_median: quantile(delays, 0.5), delay_ms_p99: quantile(delays, 0.99), delay_samples: delays.length,
    page_errors: perPage.reduce((a, p) => a + p.errors, 0),
    sim_exit: simOut.code, cockpit_exit: cockpitOut.code,
    sim_flown_s: pace ? Number(pace[1]) : NaN, sim_stepping_ms: pace ? Number(pace[3]) : NaN,
    sim_spare_x: pace ? Number(pace[4]) : NaN, sim_ticks_late: pace ? Number(pace[5]) : NaN,
    sim_ticks: pace ? Number(pace[6]) : NaN, sim_latest_tick_ms: pace ? Number(pace[7]) : NaN,
  };
}

const results = [];
for (const n of pageCounts) results.push(await once(n));
writeFileSync(path.join(work, 'bench_load.json'), JSON.stringify(results, null, 2) + '\n');
const f = (v, d = 0) => (Number.isFinite(v) ? v.toFixed(d) : '-');
console.log('| pages | state events per page per s: least, median | delay to the page, ms: median, p99 | page load, ms: median, max | sim: stepping, ms per s flown | sim: stepping alone could run, x real time | sim: ticks > 20 ms late | sim: latest tick, ms |');
console.log('|---|---|---|---|---|---|---|---|');
for (const r of results)
  console.log(`| ${r.pages} | ${r.pages ? `${f(r.states_per_s_per_page_min, 1)}, ${f(r.states_per_s_per_page_median, 1)}` : '-'} | ` +
    `${f(r.delay_ms_median)}, ${f(r.delay_ms_p99)} | ${r.pages ? `${f(r.page_load_ms_median)}, ${f(r.page_load_ms_max)}` : '-'} | ` +
    `${f(r.sim_stepping_ms / r.sim_flown_s, 2)} | ${f(r.sim_spare_x)} | ${f(r.sim_ticks_late)} of ${f(r.sim_ticks)} | ${f(r.sim_latest_tick_ms, 1)} |`);
const bad = results.filter((r) => r.sim_exit !== 0 || r.page_errors > 0 || !Number.isFinite(r.sim_spare_x) ||
  (r.pages > 0 && !(r.states_per_s_per_page_min >= 9)));
if (bad.length) { console.error(`bench_load: runs with errors: ${JSON.stringify(bad)}`); process.exit(1); }

// The cockpit's page in headless Chromium (Debian's, driven by playwright-core), against
// mavoid cockpit and mavoid sim on loopback: the page loads, telemetry arrives at 10 Hz with
// its delay measured in the page, the 2-D map and the 3-D view are drawn (screenshots kept), a
// goal clicked on the map is planned, uploaded and taken, and a pop-up dropped from the page is
// avoided by the aircraft (checked in the simulator's own events, not only on the page).
// Usage: node cockpit_browser.mjs MAVOID SOURCE_DIR WORK_DIR
import { existsSync, readFileSync, rmSync, mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { checker, freePort, run, sleep } from './harness.mjs';
import { clickMap, colours2d, colours3d, launchChromium } from './browser.mjs';

const [mavoid, sourceDir, work] = process.argv.slice(2);
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const { failures, check } = checker();

const udpPort = await freePort('udp'), httpPort = await freePort('tcp');
const scenario = path.join(sourceDir, 'scenarios/fig10.yaml');
const cockpit = run(mavoid, ['cockpit', '--scenario', scenario, '--mavlink', `udpin:127.0.0.1:${udpPort}`, '--http', `127.0.0.1:${httpPort}`,
  '--tlog', path.join(work, 'link.tlog'), '--duration', '50', '--quiet']);
await sleep(800);
const sim = run(mavoid, ['sim', '--scenario', scenario, '--mavlink', `udpout:127.0.0.1:${udpPort}`, '--speed', '2', '--duration', '45',
  '--out', path.join(work, 'sim'), '--force', '--quiet']);
const hardStop = setTimeout(() => { check(false, 'the test took more than 150 s'); cockpit.p.kill('SIGKILL'); sim.p.kill('SIGKILL'); }, 150000);

let browser;
const report = {};
try {
  browser = await launchChromium('cockpit_browser');
  const page = await browser.newPage({ viewport: { width: 1200, height: 1150 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const t0 = Date.now();
  await page.goto(`http://127.0.0.1:${httpPort}/`);
  await page.waitForFunction(() => document.body.dataset.ready === 'yes', null, { timeout: 20000 });
  report.load_ms = Date.now() - t0;
  await page.waitForFunction(() => window.cockpit.vehicle && window.cockpit.vehicle.position, null, { timeout: 30000 });

  // Telemetry at 10 Hz, and its delay from the cockpit to the page.
  const before = await page.evaluate(() => window.cockpit.events);
  await sleep(3000);
  const after = await page.evaluate(() => window.cockpit.events);
  const delays = await page.evaluate(() => window.cockpit.delays_ms.slice());
  delays.sort((a, b) => a - b);
  report.events_per_s = (after - before) / 3;
  report.delay_ms_median = delays[Math.floor(delays.length / 2)];
  report.delay_ms_p90 = delays[Math.floor(delays.length * 0.9)];
  check(report.events_per_s >= 10, `telemetry: ${report.events_per_s.toFixed(1)} events/s`);
  check(report.delay_ms_p90 < 100, `delay to the page: p90 ${report.delay_ms_p90} ms`);
  check(await page.evaluate(() => document.getElementById('link').className) === 'ok', 'the page shows the link up');
  check(/m\/s/.test(await page.textContent('#airspeed')), 'the airspeed instrument');

  // The 2-D map drawn (many colours on the canvas), the 3-D view drawn by WebGL.
  const c2 = await colours2d(page);
  check(c2 > 5, `the 2-D map has ${c2} colours`);
  check(await page.evaluate(() => document.body.dataset.webgl) === 'ok', 'three.js drew the 3-D view with WebGL');
  const c3 = await colours3d(page);
  check(c3 > 5, `the 3-D view has ${c3} colours`);
  await page.locator('#map').screenshot({ path: path.join(work, 'cockpit-2d.png') });
  await page.locator('#view3d').screenshot({ path: path.join(work, 'cockpit-3d.png') });

  // A goal clicked on the map, planned, uploaded.
  const goal = await page.evaluate(() => [window.cockpit.vehicle.position[0] + 500, window.cockpit.vehicle.position[1] + 200]);
  await clickMap(page, goal[0], goal[1]);
  await page.click('#plan');
  await page.waitForFunction(() => /plan: \d+ waypoints/.test(document.getElementById('answer').textContent), null, { timeout: 10000 });
  await page.click('#upload');
  await page.waitForFunction(() => window.cockpit.lastMission, null, { timeout: 15000 });
  check(await page.evaluate(() => window.cockpit.lastMission.ok), 'the mission uploaded from the page was taken');
  await sleep(3000);  // into the turn onto the new path
  // Then onto the path itself, headed at the goal: the pop-up goes 250 m ahead on the course,
  // and dropped mid-turn it can miss the path, so that nothing is avoided (under load the turn's
  // phase after a fixed sleep varied, and the test failed). Never longer than 15 s.
  await page.waitForFunction(([gn, ge]) => {
    const v = window.cockpit.vehicle;
    if (!v || !v.position || !v.hud || v.hud.heading_deg === undefined) return false;
    const bearing = (Math.atan2(ge - v.position[1], gn - v.position[0]) * 180) / Math.PI;
    return Math.abs(((((v.hud.heading_deg - bearing) % 360) + 540) % 360) - 180) < 8;
  }, goal, { timeout: 15000 }).catch(() => {});
  // A pop-up ahead of the aircraft, from the page.
  const dropped = page.waitForResponse((r) => r.url().endsWith('/api/request') && r.request().postData().includes('popup'));
  await page.click('#popup');
  const answer = await (await dropped).json();
  check(answer.ok, `the pop-up: ${JSON.stringify(answer)}`);
  report.popup_at = answer.at;
  await page.waitForFunction(() => window.cockpit.decision && window.cockpit.decision.kind, null, { timeout: 30000 });
  await sleep(4000);
  await page.locator('#map').screenshot({ path: path.join(work, 'cockpit-2d-avoiding.png') });
  await page.screenshot({ path: path.join(work, 'cockpit.png') });
  check(errors.length === 0, `page errors: ${errors.join('; ')}`);
} catch (e) {
  check(false, `error: ${e.stack}`);
} finally {
  if (browser) await browser.close();
  const [s, c] = [await sim.exited, await cockpit.exited];
  clearTimeout(hardStop);
  check(s.code === 0, `mavoid sim exited ${s.code}: ${s.out}`);
  check(c.code === 0, `mavoid cockpit exited ${c.code}: ${c.out}`);
  // The simulator's record: an avoidance that used points of the dropped pop-up, no collision.
  const eventsFile = path.join(work, 'sim/events.jsonl');
  if (existsSync(eventsFile) && report.popup_at) {
    const events = readFileSync(eventsFile, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
    const [pn, pe] = report.popup_at;
    const round = events.filter((e) => e.event === 'avoidance' && (e.points_ne_m || []).some(([n, e2]) => Math.hypot(n - pn, e2 - pe) < 20));
    check(round.length > 0, 'the simulator recorded an avoidance round the pop-up dropped from the page');
    check(!events.some((e) => e.event === 'collision'), 'no collision');
  } else check(false, 'the simulator wrote its events');
  writeFileSync(path.join(work, 'report.json'), JSON.stringify(report, null, 2) + '\n');
  if (failures.length) { console.error(`cockpit_browser: ${failures.length} failures`); process.exit(1); }
  console.log(`cockpit_browser: page loaded in ${report.load_ms} ms; ${report.events_per_s.toFixed(1)} events/s, delay median ` +
    `${report.delay_ms_median} ms, p90 ${report.delay_ms_p90} ms; plan, upload and a pop-up avoided from the page; screenshots in ${work}`);
}

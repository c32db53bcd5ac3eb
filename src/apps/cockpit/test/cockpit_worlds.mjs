// The cockpit's page over the two other kinds of world it draws: a generated city with no
// vehicle yet (a plan through waypoints clicked on the map, round the blocks), and a real DEM
// (San Francisco's 1 arc-second GeoTIFF, fetched by scripts/fetch-test-data.sh) with mavoid sim
// flying 80 m above it: the terrain is shaded in 2-D and meshed in 3-D, and the aircraft the
// page shows flies above the terrain the page draws under it; then that flight's .tlog
// replayed. Screenshots are kept.
// Usage: node cockpit_worlds.mjs MAVOID SOURCE_DIR WORK_DIR
import { existsSync, readFileSync, rmSync, mkdirSync, statSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { checker, freePort, run, sleep } from './harness.mjs';
import { clickMap, colours2d, colours3d, launchChromium } from './browser.mjs';

const [mavoid, sourceDir, work] = process.argv.slice(2);
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const { failures, check } = checker();
const report = {};
const running = [];
const hardStop = setTimeout(() => { check(false, 'the test took more than 170 s'); for (const r of running) r.p.kill('SIGKILL'); }, 170000);

// Ctrl-C (SIGINT) and how long the program took to stop after it: a program that ignored it
// would still exit 0 at its --duration, tens of seconds on.
async function interrupt(program, name) {
  const t0 = Date.now();
  program.p.kill('SIGINT');
  const r = await program.exited;
  (report.stopped_ms = report.stopped_ms || {})[name] = Date.now() - t0;
  return { ...r, ms: Date.now() - t0 };
}

async function openPage(browser, httpPort) {
  const page = await browser.newPage({ viewport: { width: 1200, height: 1150 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`http://127.0.0.1:${httpPort}/`);
  await page.waitForFunction(() => document.body.dataset.ready === 'yes', null, { timeout: 20000 });
  return { page, errors };
}

// A city of 6 x 6 blocks with 25 m streets: start, two waypoints and the goal at crossings.
async function city(browser) {
  const httpPort = await freePort('tcp'), udpPort = await freePort('udp');
  const cockpit = run(mavoid, ['cockpit', '--blocks', '6', '--street-width', '25', '--city-seed', '7', '--turn-radius', '25',
    '--altitude', '30', '--mavlink', `udpin:127.0.0.1:${udpPort}`, '--http', `127.0.0.1:${httpPort}`, '--tlog', '',
    '--duration', '40', '--quiet']);
  running.push(cockpit);
  await sleep(600);
  try {
    const { page, errors } = await openPage(browser, httpPort);
    const pitch = 75;  // street + building
    await clickMap(page, 0, 0, ['Shift']);
    await page.selectOption('#clickmode', 'waypoint');
    await clickMap(page, 6 * pitch, 0);
    await clickMap(page, 3 * pitch, 4 * pitch);
    await page.selectOption('#clickmode', 'goal');
    await clickMap(page, 6 * pitch, 6 * pitch);
    const via = await page.evaluate(() => window.cockpit.via.slice());
    check(via.length === 2, `two waypoints clicked: ${JSON.stringify(via)}`);
    await page.click('#plan');
    await page.waitForFunction(() => /^plan: /.test(document.getElementById('answer').textContent), null, { timeout: 15000 });
    const answer = await page.textContent('#answer');
    check(/plan: \d+ waypoints/.test(answer), `the plan through the waypoints: ${answer}`);
    const plan = await page.evaluate(() => window.cockpit.plan.slice());
    let next = 0;
    for (const p of plan) if (next < via.length && Math.hypot(p[0] - via[next][0], p[1] - via[next][1]) < 1e-6) ++next;
    check(next === via.length, `the plan passes both waypoints in order (${next} of ${via.length})`);
    check(plan.length > via.length + 2, `a plan of ${plan.length} waypoints goes round the blocks, not straight across`);
    report.city_colours_2d = await colours2d(page);
    report.city_colours_3d = await colours3d(page);
    check(report.city_colours_2d > 5, `the city's 2-D map has ${report.city_colours_2d} colours`);
    check(await page.evaluate(() => document.body.dataset.webgl) === 'ok', 'three.js drew the city in 3-D');
    check(report.city_colours_3d > 5, `the city's 3-D view has ${report.city_colours_3d} colours`);
    check(await page.evaluate(() => document.body.dataset.terrainPosts) === undefined, 'flat ground: no terrain mesh');
    await page.screenshot({ path: path.join(work, 'city.png') });
    check(errors.length === 0, `city page errors: ${errors.join('; ')}`);
  } finally {
    const c = await interrupt(cockpit, 'city cockpit');
    check(c.code === 0 && c.ms < 3000, `mavoid cockpit (city) exited ${c.code} ${c.ms} ms after Ctrl-C: ${c.out}`);
  }
}

// The terrain scenario, flown live by mavoid sim at four times real time.
async function dem(browser) {
  const scenario = path.join(sourceDir, 'scenarios/terrain-height.yaml');
  if (!existsSync(path.join(sourceDir, 'test-data/elevation1.tif'))) {
    check(false, 'test-data/elevation1.tif is absent: run scripts/fetch-test-data.sh');
    return;
  }
  const httpPort = await freePort('tcp'), udpPort = await freePort('udp');
  const cockpit = run(mavoid, ['cockpit', '--scenario', scenario, '--mavlink', `udpin:127.0.0.1:${udpPort}`,
    '--http', `127.0.0.1:${httpPort}`, '--tlog', path.join(work, 'dem.tlog'), '--duration', '60', '--quiet']);
  running.push(cockpit);
  await sleep(600);
  const sim = run(mavoid, ['sim', '--scenario', scenario, '--mavlink', `udpout:127.0.0.1:${udpPort}`, '--speed', '4',
    '--duration', '40', '--out', path.join(work, 'dem-sim'), '--force', '--quiet']);
  running.push(sim);
  try {
    const { page, errors } = await openPage(browser, httpPort);
    const view = await page.evaluate(() => {
      const v = window.cockpit.world.terrain_view;
      return { type: v.type, rows: v.rows, cols: v.cols, min_m: v.min_m, max_m: v.max_m, step_m: v.step_m };
    });
    report.dem_view = view;
    check(view.type === 'grid' && view.rows * view.cols > 400, `the DEM's view: ${JSON.stringify(view)}`);
    check(view.max_m - view.min_m > 50, `San Francisco's hills: ${view.min_m} to ${view.max_m} m`);
    check(Number(await page.evaluate(() => document.body.dataset.terrainPosts)) === view.rows * view.cols,
      'the 3-D view meshes every post of the view');
    // Heard for a while: the aircraft's altitude against the terrain the page draws under it.
    await page.waitForFunction(() => window.cockpit.vehicle && window.cockpit.vehicle.position, null, { timeout: 30000 });
    const heights = [];
    for (let i = 0; i < 12; ++i) {
      await sleep(1000);
      heights.push(await page.evaluate(() => {
        const p = window.cockpit.vehicle.position;
        return p[2] - window.cockpitView.groundAt(p[0], p[1]);
      }));
    }
    heights.sort((a, b) => a - b);
    report.dem_height_above_drawn_terrain_m = { min: heights[0], median: heights[6], max: heights[11] };
    check(heights[0] > 20 && heights[6] > 50 && heights[6] < 120,
      `the aircraft flies about 80 m above the terrain drawn under it: ${heights.map((h) => h.toFixed(0)).join(', ')} m`);
    // The right way round: the highest post is drawn in the high tint (red over green), the
    // lowest in the low one, where the map's transform puts them (a flipped picture fails).
    const tints = await page.evaluate(() => {
      const v = window.cockpit.world.terrain_view, c = document.getElementById('map').getContext('2d');
      let hi = 0, lo = 0;
      v.heights_m.forEach((h, k) => { if (h > v.heights_m[hi]) hi = k; if (h < v.heights_m[lo]) lo = k; });
      const at = (k) => {
        const [x, y] = window.cockpitView.px(v.north_min_m + Math.floor(k / v.cols) * v.step_m, v.east_min_m + (k % v.cols) * v.step_m);
        const d = c.getImageData(Math.round(x), Math.round(y), 1, 1).data;
        return d[0] / Math.max(1, d[1]);
      };
      return { high: at(hi), low: at(lo) };
    });
    report.dem_red_over_green = tints;
    check(tints.high > 1.1 && tints.low < 0.95, `the terrain drawn the right way round: red/green ${tints.high.toFixed(2)} at the highest post, ${tints.low.toFixed(2)} at the lowest`);
    report.dem_colours_2d = await colours2d(page);
    report.dem_colours_3d = await colours3d(page);
    check(report.dem_colours_2d > 100, `the shaded terrain: ${report.dem_colours_2d} colours in 2-D`);
    check(report.dem_colours_3d > 20, `the terrain in 3-D: ${report.dem_colours_3d} colours`);
    await page.screenshot({ path: path.join(work, 'dem.png') });
    check(errors.length === 0, `DEM page errors: ${errors.join('; ')}`);
  } finally {
    const [s, c] = await Promise.all([interrupt(sim, 'DEM sim'), interrupt(cockpit, 'DEM cockpit')]);
    // Ctrl-C ends both cleanly and at once: the flight so far is written, the link's record closed.
    check(s.code === 0 && s.ms < 3000, `mavoid sim (DEM) exited ${s.code} ${s.ms} ms after Ctrl-C: ${s.out}`);
    check(c.code === 0 && c.ms < 3000, `mavoid cockpit (DEM) exited ${c.code} ${c.ms} ms after Ctrl-C: ${c.out}`);
    const summary = path.join(work, 'dem-sim/summary.json');
    check(existsSync(summary) && /"interrupted"/.test(readFileSync(summary, 'utf8')), 'the interrupted flight is written, and says so');
    const tlog = path.join(work, 'dem.tlog');
    check(existsSync(tlog) && statSync(tlog).size > 1000 && !existsSync(`${tlog}.part`), 'the link recorded under its own name');
  }
}

// The DEM flight's .tlog replayed: the page shows the recorded flight at its own pace, the
// aircraft over the same terrain, with no vehicle on any link.
async function replay(browser) {
  const tlog = path.join(work, 'dem.tlog');
  if (!existsSync(tlog)) { check(false, 'no dem.tlog to replay'); return; }
  const httpPort = await freePort('tcp');
  const cockpit = run(mavoid, ['cockpit', '--scenario', path.join(sourceDir, 'scenarios/terrain-height.yaml'), '--replay', tlog,
    '--http', `127.0.0.1:${httpPort}`, '--duration', '40', '--quiet']);
  running.push(cockpit);
  await sleep(600);
  try {
    const { page, errors } = await openPage(browser, httpPort);
    await page.waitForFunction(() => window.cockpit.vehicle && window.cockpit.vehicle.position, null, { timeout: 20000 });
    const before = await page.evaluate(() => ({ events: window.cockpit.events, track: window.cockpit.track.length }));
    await sleep(3000);
    const after = await page.evaluate(() => {
      const p = window.cockpit.vehicle.position;
      const ground = window.cockpitView.groundAt(p[0], p[1]);
      return { events: window.cockpit.events, track: window.cockpit.track.length, above_m: p[2] - ground,
               simulated: window.cockpit.vehicle.simulated, link: document.getElementById('link').className };
    });
    report.replay = { events_per_s: (after.events - before.events) / 3, track_points: after.track, above_terrain_m: after.above_m };
    check(report.replay.events_per_s >= 8, `the replay comes at the recording's pace: ${report.replay.events_per_s.toFixed(1)} events/s`);
    check(after.track > before.track + 10, `the replayed track grows: ${before.track} to ${after.track} points`);
    check(after.above_m > 40 && after.above_m < 130, `the replayed aircraft over the terrain: ${after.above_m.toFixed(0)} m above it`);
    check(after.simulated === true && after.link === 'ok', 'the recorded vehicle as it was: mavoid sim, the link up');
    await page.screenshot({ path: path.join(work, 'replay.png') });
    check(errors.length === 0, `replay page errors: ${errors.join('; ')}`);
  } finally {
    const c = await interrupt(cockpit, 'replay cockpit');
    check(c.code === 0 && c.ms < 3000, `mavoid cockpit --replay exited ${c.code} ${c.ms} ms after Ctrl-C: ${c.out}`);
  }
}

let browser;
try {
  browser = await launchChromium('cockpit_worlds');
  await city(browser);
  await dem(browser);
  await replay(browser);
} catch (e) {
  check(false, `error: ${e.stack}`);
} finally {
  if (browser) await browser.close();
  clearTimeout(hardStop);
  writeFileSync(path.join(work, 'report.json'), JSON.stringify(report, null, 2) + '\n');
  if (failures.length) { console.error(`cockpit_worlds: ${failures.length} failures`); process.exit(1); }
  console.log(`cockpit_worlds: a city planned through clicked waypoints, a DEM shaded and flown over; ${JSON.stringify(report)}`);
}

// What the browser tests share: Debian's Chromium launched headless through playwright-core
// (software WebGL: SwiftShader through ANGLE, see the design notes on WebGL in headless
// Chromium), how many colours a view shows, and where a local point falls on the 2-D map.
import { createRequire } from 'node:module';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));

// The browser, or exits with the reason and the command that installs what is missing.
export async function launchChromium(who) {
  const require = createRequire(path.join(here, 'package.json'));
  let chromium;
  try {
    ({ chromium } = require('playwright-core'));
  } catch {
    console.error(`${who}: playwright-core is not installed in ${here}; run scripts/install-node-test-deps.sh`);
    process.exit(1);
  }
  const browserPath = ['/usr/bin/chromium', '/usr/lib/chromium/chromium'].find((p) => existsSync(p));
  if (!browserPath) {
    console.error(`${who}: no /usr/bin/chromium (Debian package chromium; scripts/install-deps.sh installs it)`);
    process.exit(1);
  }
  return chromium.launch({
    executablePath: browserPath, headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}

// Distinct colours in the 2-D map and in the 3-D view (a blank or failed view has one or two).
export const colours2d = (page) => page.evaluate(() => {
  const c = document.getElementById('map'), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  const seen = new Set();
  for (let i = 0; i < d.length; i += 4 * 7) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
  return seen.size;
});
export const colours3d = (page) => page.evaluate(() => {
  const gl = document.querySelector('#view3d canvas');
  if (!gl) return 0;
  const c = document.createElement('canvas'); c.width = gl.width; c.height = gl.height;
  const x = c.getContext('2d'); x.drawImage(gl, 0, 0);
  const d = x.getImageData(0, 0, c.width, c.height).data, seen = new Set();
  for (let i = 0; i < d.length; i += 4 * 11) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
  return seen.size;
});

// A click on the 2-D map at a local (north, east) point, through the page's own transform.
export async function clickMap(page, north, east, modifiers = []) {
  const box = await page.locator('#map').boundingBox();
  const [x, y] = await page.evaluate(([n, e]) => window.cockpitView.px(n, e), [north, east]);
  for (const key of modifiers) await page.keyboard.down(key);
  await page.mouse.click(box.x + x, box.y + y);
  for (const key of modifiers) await page.keyboard.up(key);
}

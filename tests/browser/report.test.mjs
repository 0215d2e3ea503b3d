// End-to-end test of the HTML report in a real browser: Debian's Chromium, headless, driven by playwright-core.
// It makes a built-in example, segments it with --report, opens report.html from the file system, switches
// levels and views through the page's own controls, and checks what the canvas and the histograms show.
// Usage: node report.test.mjs RUGOSA_BINARY WORK_DIR   (screenshots go to WORK_DIR/screenshots)

import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [rugosa, work] = process.argv.slice(2);
if (!rugosa || !work) {
  console.error('usage: node report.test.mjs RUGOSA_BINARY WORK_DIR');
  process.exit(2);
}
const require = createRequire(new URL('../../report/package.json', import.meta.url));
const { chromium } = require('playwright-core');
const browserPath = process.env.RUGOSA_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(browserPath)) {
  console.error(`no Chromium at ${browserPath}: scripts/setup.sh installs Debian's chromium package`);
  process.exit(1);
}

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) ++failures;
}

rmSync(work, { recursive: true, force: true });
const shots = path.join(work, 'screenshots');
mkdirSync(shots, { recursive: true });
const run = (...args) => execFileSync(rugosa, args, { stdio: ['ignore', 'pipe', 'inherit'] }).toString();
run('example', 'sphere', '--levels', '5', '--seed', '1', '-o', path.join(work, 'sphere.ply'));
// Three classes give ten regions on the finer levels: enough colours for the count to mean something.
run('segment', path.join(work, 'sphere.ply'), '-o', path.join(work, 'seg'), '--clusters', '3', '--report');
const summary = JSON.parse(readFileSync(path.join(work, 'seg', 'summary.json'), 'utf8'));
const regionsOf = new Map(summary.levels.map((l) => [l.level, l.regions]));

const browser = await chromium.launch({
  executablePath: browserPath,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const errors = [];
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!r.url().startsWith('file:') && !r.url().startsWith('data:')) errors.push(`network request: ${r.url()}`); });
  await page.goto(pathToFileURL(path.join(work, 'seg', 'report.html')).href);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 30000 });
  check(await page.evaluate(() => !!document.querySelector('#canvas').getContext('webgl2') || !!window.rugosaReport?.renderer),
    'the page has a WebGL canvas');

  // Palette colours seen on the canvas: exact matches (within rounding) of at least 3 pixels.
  const colorsSeen = () => page.evaluate(() => {
    const r = window.rugosaReport;
    r.render();
    const src = document.querySelector('#canvas');
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height;
    const g = c.getContext('2d', { willReadFrequently: true });
    g.drawImage(src, 0, 0);
    const px = g.getImageData(0, 0, c.width, c.height).data;
    const palette = r.entries[r.current].palette;
    const hits = new Array(palette.length).fill(0);
    for (let i = 0; i < px.length; i += 4)
      for (let k = 0; k < palette.length; ++k) {
        const p = palette[k];
        if (Math.abs(px[i] - p[0]) <= 2 && Math.abs(px[i + 1] - p[1]) <= 2 && Math.abs(px[i + 2] - p[2]) <= 2) {
          ++hits[k];
          break;
        }
      }
    return hits.map((h, k) => (h >= 3 ? k : -1)).filter((k) => k >= 0);
  });
  const distinctColors = () => page.evaluate(() => {
    const src = document.querySelector('#canvas');
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const px = g.getImageData(0, 0, c.width, c.height).data;
    const set = new Set();
    for (let i = 0; i < px.length; i += 4) set.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
    return set.size;
  });

  const levelOptions = await page.$$eval('#level option', (os) => os.map((o) => ({ value: o.value, text: o.textContent })));
  check(levelOptions.length === summary.levels.length + 1, `the level selector lists ${summary.levels.length} levels and the input (${levelOptions.length} entries)`);
  await page.uncheck('#shading');
  for (const o of levelOptions) {
    await page.selectOption('#level', o.value);
    await page.selectOption('#view', 'regions');
    const level = +(await page.getAttribute('body', 'data-level'));
    const expected = level >= 0 ? regionsOf.get(level) : regionsOf.get(summary.parameters.color_level);
    const seen = new Set();
    for (const look of ['front', 'back', 'left', 'right', 'top', 'bottom']) {
      await page.click(`[data-look="${look}"]`);
      for (const k of await colorsSeen()) seen.add(k);
    }
    check(seen.size >= expected, `${o.text}: ${seen.size} region colours on the canvas, the summary has ${expected} regions`);
    await page.click('#reset');
    await page.screenshot({ path: path.join(shots, `${level >= 0 ? `level${level}` : 'input'}-regions.png`) });
  }

  // Every view of the finest level: something is drawn, and the legend says what.
  await page.check('#shading');
  const finest = summary.levels[summary.levels.length - 1].level;
  await page.selectOption('#level', String(levelOptions.findIndex((o) => o.text.startsWith(`level ${finest} `))));
  const views = await page.$$eval('#view option', (os) => os.map((o) => o.value));
  check(views.includes('classes') && views.filter((v) => v.startsWith('measure:')).length >= 4,
    `views: ${views.join(', ')}`);
  for (const v of views) {
    await page.selectOption('#view', v);
    check((await page.getAttribute('body', 'data-view')) === v, `view ${v} selected`);
    const n = await distinctColors();
    check(n >= 50, `view ${v}: ${n} distinct colours on the canvas (shaded)`);
    if (v.startsWith('measure:')) {
      const legend = await page.textContent('#legend');
      check(/min/.test(legend) && /max/.test(legend), `view ${v}: the legend gives min and max`);
    }
    await page.screenshot({ path: path.join(shots, `level${finest}-${v.replace(':', '-')}.png`) });
  }
  await page.check('#wireframe');
  const before = await distinctColors();
  check(before >= 50, `wireframe on: ${before} distinct colours`);
  await page.screenshot({ path: path.join(shots, `level${finest}-wireframe.png`) });
  await page.uncheck('#wireframe');

  // Orbit and zoom with the mouse change the picture; reset brings it back.
  const canvasBox = await page.locator('#canvas').boundingBox();
  await page.click('#reset');
  const reference = await page.evaluate(() => document.querySelector('#canvas').toDataURL());
  await page.mouse.move(canvasBox.x + canvasBox.width / 2, canvasBox.y + canvasBox.height / 2);
  await page.mouse.down();
  await page.mouse.move(canvasBox.x + canvasBox.width / 2 + 150, canvasBox.y + canvasBox.height / 2 + 40, { steps: 8 });
  await page.mouse.up();
  await page.mouse.wheel(0, -400);
  await page.waitForTimeout(200);
  const moved = await page.evaluate(() => document.querySelector('#canvas').toDataURL());
  check(moved !== reference, 'dragging and the wheel move the view');
  await page.click('#reset');
  const back = await page.evaluate(() => document.querySelector('#canvas').toDataURL());
  check(back === reference, 'reset restores the first view');

  // The histograms (Fig. 3): one plot per level and measure, with bars.
  const plots = await page.$$eval('#histograms svg', (svgs) => svgs.map((s) => [...s.querySelectorAll('rect.bar')].filter((r) => +r.getAttribute('height') > 0).length));
  const measures = (await page.$$eval('#view option', (os) => os.filter((o) => o.value.startsWith('measure:')).length));
  check(plots.length === summary.levels.length * measures, `${plots.length} histograms for ${summary.levels.length} levels x ${measures} measures`);
  check(plots.length > 0 && plots.every((bars) => bars > 0), 'every histogram has bars');
  const tableRows = await page.$$eval('#levels tbody tr', (rs) => rs.length);
  check(tableRows === summary.levels.length, `the level table has ${tableRows} rows`);
  const regionRows = await page.$$eval('#regions tbody tr', (rs) => rs.length);
  check(regionRows === regionsOf.get(finest), `the region table of level ${finest} has ${regionRows} rows`);
  await page.screenshot({ path: path.join(shots, 'full-page.png'), fullPage: true });
} finally {
  await browser.close();
}
check(errors.length === 0, `no console errors${errors.length ? `: ${errors.join(' | ')}` : ''}`);
console.log(`screenshots in ${shots}`);
process.exit(failures ? 1 : 0);

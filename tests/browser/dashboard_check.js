// Loads the dashboard in Debian's headless Chromium (playwright-core) and
// reports, as one JSON line, what a person would see: the experiment's
// name, the generation count at load and a few seconds later, whether the
// fitness chart and the replay canvas have drawn something, the worker
// table's rows, the replay's verdict and the slope its ground is drawn at.
// Takes a screenshot.
//   node dashboard_check.js URL SCREENSHOT.png [SECONDS_TO_WATCH] [CLIP_HEIGHT]
// CLIP_HEIGHT: the screenshot is the page's top this many pixels high
// (the docs' pictures), else the whole page.
'use strict';

const { chromium } = require('playwright-core');

// What a canvas shows: its pixels that differ from its first one (its
// background: a canvas that drew nothing has none), and those of the
// creature's colours (the halves' orange and blue); -1 without the canvas.
async function canvasPixels(page, selector) {
  return page.evaluate(sel => {
    const source = document.querySelector(sel);
    if (!source) return { drawn: -1, creature: -1 };
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(source, 0, 0);
    const data = ctx.getImageData(0, 0, copy.width, copy.height).data;
    const [r0, g0, b0, a0] = [data[0], data[1], data[2], data[3]];
    let drawn = 0, creature = 0;
    for (let i = 0; i < data.length; i += 4) {
      const [r, g, b, a] = [data[i], data[i + 1], data[i + 2], data[i + 3]];
      if (Math.abs(r - r0) + Math.abs(g - g0) + Math.abs(b - b0) + Math.abs(a - a0) > 30) ++drawn;
      if ((r > 120 && r > b + 60) || (b > 100 && b > r + 60)) ++creature;
    }
    return { drawn, creature };
  }, selector);
}

async function main() {
  const [url, screenshot, watch, clipHeight] = process.argv.slice(2);
  const browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const errors = [];
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 1500 } });
    page.on('pageerror', e => errors.push(String(e)));
    page.on('console', m => { if (m.type() === 'error') errors.push(m.text()); });
    await page.goto(url);
    await page.waitForFunction(() => document.getElementById('experiment').textContent !== '–',
                               null, { timeout: 30000 });
    const generationAt = () => page.evaluate(() => document.getElementById('generation').textContent);
    const first = await generationAt();
    await page.waitForTimeout(1000 * Number(watch || 8));
    const later = await generationAt();
    await page.waitForFunction(() => document.getElementById('replay').dataset.rendered === 'true',
                               null, { timeout: 60000 }).catch(() => {});
    await page.waitForTimeout(1000);  // a few replay frames
    const chart = await canvasPixels(page, '#fitness-chart');
    const replay = await canvasPixels(page, '#replay canvas');
    const result = {
      experiment: await page.evaluate(() => document.getElementById('experiment').textContent),
      state: await page.evaluate(() => document.getElementById('state').textContent),
      generation_first: first,
      generation_later: later,
      chart_pixels: chart.drawn,
      worker_rows: await page.evaluate(() => document.querySelectorAll('#workers tbody tr').length),
      operator_rows: await page.evaluate(() => document.querySelectorAll('#operators tbody tr').length),
      replay_pixels: replay.drawn,
      replay_creature_pixels: replay.creature,
      replay_matches: await page.evaluate(() => document.getElementById('replay').dataset.matches),
      replay_info: await page.evaluate(() => document.getElementById('replay-info').textContent),
      // The slope the replay's ground is drawn at (deg from the horizontal).
      replay_ground_tilt_deg: await page.evaluate(() => document.getElementById('replay').dataset.groundTiltDeg),
      connection: await page.evaluate(() => document.getElementById('connection').textContent),
      errors,
    };
    await page.screenshot(clipHeight
      ? { path: screenshot, clip: { x: 0, y: 0, width: 1280, height: Number(clipHeight) } }
      : { path: screenshot, fullPage: true });
    console.log(JSON.stringify(result));
  } finally {
    await browser.close();
  }
}

main().catch(e => {
  console.error(e.stack || String(e));
  process.exit(1);
});

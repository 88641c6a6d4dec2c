// Loads the dashboard in Debian's headless Chromium (playwright-core) and
// reports, as one JSON line, what a person would see: the experiment's
// name, the generation count at load and a few seconds later, whether the
// fitness chart and the replay canvas have drawn something, the worker
// table's rows, the replay's verdict and the slope its ground is drawn at,
// with connectors its welded frames, stages and timeline, and BUILD's
// goal slots and placed frames.
// Takes a screenshot.
//   node dashboard_check.js URL SCREENSHOT.png [SECONDS_TO_WATCH] [CLIP_HEIGHT]
// CLIP_HEIGHT: the screenshot is the page's top this many pixels high
// (the docs' pictures), else the whole page.
'use strict';

const { launch, canvasPixels, runCheck } = require('./browser_page');

async function main() {
  const [url, screenshot, watch, clipHeight] = process.argv.slice(2);
  const browser = await launch();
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
      // With connectors: the frames with a welded face and with a stage, and
      // the event marks on the timeline (its cursor left out).
      replay_welded_frames: await page.evaluate(() => document.getElementById('replay').dataset.weldedFrames),
      replay_stage_frames: await page.evaluate(() => document.getElementById('replay').dataset.stageFrames),
      // BUILD's: its goal slots and the frames with a block placed.
      replay_slots: await page.evaluate(() => document.getElementById('replay').dataset.slots),
      replay_placed_frames: await page.evaluate(() => document.getElementById('replay').dataset.placedFrames),
      timeline_hidden: await page.evaluate(() => document.getElementById('replay-timeline').hidden),
      timeline_marks: await page.evaluate(
        () => document.querySelectorAll('#replay-timeline span:not(.cursor)').length),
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

runCheck(main);

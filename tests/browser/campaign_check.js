// Loads a live campaign's dashboard in Debian's headless Chromium
// (playwright-core) and reports, as one JSON line, what a person would see:
// the campaign's figures (runs done of all, its rate, its ETA), the runs
// table's rows (state, generation, rate, ETA of each) at load and a few
// seconds later, and whether the fitness chart has drawn curves. Takes a
// screenshot of the whole page.
//   node campaign_check.js URL SCREENSHOT.png [SECONDS_TO_WATCH]
'use strict';

const { chromium } = require('playwright-core');

// Pixels of the chart canvas that differ from its background.
async function chartPixels(page) {
  return page.evaluate(() => {
    const source = document.querySelector('#fitness-chart');
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(source, 0, 0);
    const data = ctx.getImageData(0, 0, copy.width, copy.height).data;
    let drawn = 0;
    for (let i = 0; i < data.length; i += 4)
      if (Math.abs(data[i] - data[0]) + Math.abs(data[i + 1] - data[1]) + Math.abs(data[i + 2] - data[2]) +
          Math.abs(data[i + 3] - data[3]) > 30) ++drawn;
    return drawn;
  });
}

async function seen(page) {
  return page.evaluate(() => ({
    campaign_hidden: document.getElementById('campaign-section').hidden,
    campaign_state: document.getElementById('campaign-state').textContent,
    campaign_runs: document.getElementById('campaign-runs').textContent,
    campaign_rate: document.getElementById('campaign-rate').textContent,
    campaign_eta: document.getElementById('campaign-eta').textContent,
    runs: [...document.querySelectorAll('#runs tbody tr')].map(
      tr => [...tr.children].map(td => td.textContent)),
    curves: (window.Chart && Chart.getChart('fitness-chart'))
      ? Chart.getChart('fitness-chart').data.datasets.filter(d => d.data.length > 0).length : 0,
  }));
}

async function main() {
  const [url, screenshot, watch] = process.argv.slice(2);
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
    await page.waitForFunction(() => !document.getElementById('campaign-section').hidden &&
                                     document.querySelectorAll('#runs tbody tr').length > 0,
                               null, { timeout: 30000 });
    const first = await seen(page);
    await page.waitForTimeout(1000 * Number(watch || 8));
    const later = await seen(page);
    const result = { first, later, chart_pixels: await chartPixels(page),
                     connection: await page.evaluate(() => document.getElementById('connection').textContent),
                     errors };
    await page.screenshot({ path: screenshot, fullPage: true });
    console.log(JSON.stringify(result));
  } finally {
    await browser.close();
  }
}

main().catch(e => {
  console.error(e.stack || String(e));
  process.exit(1);
});

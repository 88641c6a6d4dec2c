// Loads a live campaign's dashboard in Debian's headless Chromium
// (playwright-core) and reports, as one JSON line, what a person would see:
// the campaign's figures (runs done of all, its rate, its ETA), the runs
// table's rows (state, generation, rate, ETA of each) at load and a few
// seconds later, and whether the fitness chart has drawn curves. Takes a
// screenshot of the whole page.
//   node campaign_check.js URL SCREENSHOT.png [SECONDS_TO_WATCH]
'use strict';

const { launch, canvasPixels, runCheck } = require('./browser_page');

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
  const browser = await launch();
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
    const result = { first, later, chart_pixels: (await canvasPixels(page, '#fitness-chart')).drawn,
                     connection: await page.evaluate(() => document.getElementById('connection').textContent),
                     errors };
    await page.screenshot({ path: screenshot, fullPage: true });
    console.log(JSON.stringify(result));
  } finally {
    await browser.close();
  }
}

runCheck(main);

// What the dashboard's browser checks share: Debian's headless Chromium,
// launched the same way, and what a canvas shows.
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

// Debian's Chromium, headless, drawing WebGL in software (SwiftShader).
function launch() {
  return chromium.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
}

// Runs a check's main: an error goes to stderr, with exit 1.
function runCheck(main) {
  main().catch(e => {
    console.error(e.stack || String(e));
    process.exit(1);
  });
}

module.exports = { launch, canvasPixels, runCheck };

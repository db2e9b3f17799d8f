// End-to-end test of the browser visualiser: serves web/dist on 127.0.0.1, opens it in
// Debian's headless chromium (WebGL2 through SwiftShader), waits for the first frame,
// presses the Browser window's Play button at the position the app publishes, takes a
// screenshot, checks that the bridge and a plot were drawn, loads a bad and a good
// scenario TOML through the file input, and fails on any console error. Before it
// presses Play it measures the DAF curves the page computes from the bridge on: the
// time their first 30 passages take and the curves' steps per second. Then, on a second
// page without the curves (?curves=off), it plays the passage at the playback slider's top
// rate (10) and at a rate no solver keeps up with (1000), and measures the passage's steps
// per second (what the solver manages inside the frames). With each, the frame's split
// (interval, solver, UI, painting; the page's data-frame-*-ms). The figures are reported,
// not asserted beyond being finite: the machine decides them.
//
//   node web/e2e/e2e.mjs [--dist web/dist] [--out web/e2e/out] [--query gl]
//
// Prints one JSON line of measurements (time to the first frame, steps/s, backend).
import { chromium } from 'playwright-core';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? args[i + 1] : dflt;
};
const dist = path.resolve(opt('dist', path.join(root, 'web/dist')));
const out = path.resolve(opt('out', path.join(here, 'out')));
const query = opt('query', '');
fs.mkdirSync(out, { recursive: true });

const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm' };
const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://127.0.0.1');
  const file = path.join(dist, url.pathname === '/' ? 'index.html' : path.normalize(url.pathname));
  if (!file.startsWith(dist) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
    res.writeHead(404).end();
    return;
  }
  res.writeHead(200, { 'Content-Type': types[path.extname(file)] ?? 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const port = server.address().port;

const failures = [];
const fail = (why) => {
  failures.push(why);
  console.error(`FAIL: ${why}`);
};
const consoleErrors = [];
const log = fs.createWriteStream(path.join(out, 'console.log'));

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const result = {};
// The frame's split (ms) from the page's status, one frame's; `frames` gathers one per
// frame while a phase runs and `medians` sums them up.
const split = (s) => Object.fromEntries(['interval', 'cpu', 'build', 'passage', 'curves', 'publish', 'ui', 'paint']
  .map((k) => [k, Number(s[`frame${k[0].toUpperCase()}${k.slice(1)}Ms`])]));
const frames = () => {
  const seen = new Map();
  return { add: (s) => seen.set(s.frames, split(s)), medians: () => {
    const rows = [...seen.values()];
    const out = { frames: rows.length };
    for (const k of Object.keys(rows[0] ?? {})) {
      const v = rows.map((r) => r[k]).sort((a, b) => a - b);
      out[k] = v[Math.floor(v.length / 2)];
    }
    return out;
  } };
};
try {
  const listen = (page) => {
    page.on('console', (m) => {
      log.write(`[${m.type()}] ${m.text()}\n`);
      if (m.type() === 'error') consoleErrors.push(m.text());
    });
    page.on('pageerror', (e) => {
      log.write(`[pageerror] ${e}\n`);
      consoleErrors.push(String(e));
    });
  };
  let page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  listen(page);
  const status = async () => page.evaluate(() => {
    const e = document.getElementById('tiedarch-status');
    return e ? { ...e.dataset } : {};
  });
  const waitStatus = async (what, test, timeout) => {
    const t0 = Date.now();
    for (;;) {
      const s = await status();
      if (test(s)) return s;
      if (Date.now() - t0 > timeout) {
        fail(`timed out after ${timeout} ms waiting for ${what}; status ${JSON.stringify(s)}`);
        return s;
      }
      await page.waitForTimeout(50);
    }
  };

  const q = ['paused', query].filter(Boolean).join('&');
  const started = Date.now();
  await page.goto(`http://127.0.0.1:${port}/?${q}`);
  let s = await waitStatus('the first frame', (s) => Number(s.frames) >= 1, 30000);
  result.first_frame_ms = Number(s.firstFrameMs);
  result.backend = s.backend;
  s = await waitStatus('the bridge (paused)', (s) => s.status === 'paused', 120000);
  result.bridge_built_ms = Date.now() - started;

  {
    // The curves: whole passages stepped in the frames, from the bridge on.
    const t0 = Date.now();
    const rates = [];
    const perFrame = frames();
    for (;;) {
      await page.waitForTimeout(100);
      const c = await status();
      perFrame.add(c);
      const r = Number(c.stepsPerSecond);
      if (r > 0) rates.push(r);
      // (Once every curve has ended the page shows no progress: its points then count.)
      if (Number(c.curvesDone) >= 30 || Number(c.curvePoints) >= 30) break;
      if (Date.now() - t0 > 180000) {
        fail(`30 curve passages took over 180 s; status ${JSON.stringify(c)}`);
        break;
      }
    }
    rates.sort((a, b) => a - b);
    result.curves_30_passages_s = (Date.now() - t0) / 1000;
    result.frame_while_curves = perFrame.medians();
    result.bridge_build_ms = Number((await status()).buildMaxMs);
    result.curve_steps_per_second_median = rates[Math.floor(rates.length / 2)] ?? 0;
    result.curve_points = Number((await status()).curvePoints);
    if (!Number.isFinite(result.curves_30_passages_s) || !(result.curve_steps_per_second_median > 0)) {
      fail(`curve measurements not finite: ${JSON.stringify(result)}`);
    }
  }
  {
    // Press a button where the app says it is (CSS px from the canvas's corner).
    const box = await page.locator('#tiedarch-canvas').boundingBox();
    const press = async (rect, name) => {
      const [x, y, w, h] = (rect ?? '').split(',').map(Number);
      if (!(w > 0 && h > 0)) fail(`no ${name} button position in ${JSON.stringify(await status())}`);
      await page.mouse.click(box.x + x + w / 2, box.y + y + h / 2);
    };
    await press(s.play, 'Play');
    s = await waitStatus('playing', (s) => s.status === 'playing', 10000);
    s = await waitStatus('12 steps of the passage', (s) => Number(s.steps) >= 12, 60000);
    await page.waitForTimeout(500);
    const shot = path.join(out, 'web-page.png');
    const png = await page.screenshot({ path: shot });
    result.screenshot = shot;

    // Saturated pixels where the bridge (3D view) and the plot (bottom panel) are: the
    // dark theme's panels are grey, the members and the plot lines are coloured.
    const counts = await page.evaluate(async (b64) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width;
      c.height = img.height;
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      const count = (x0, y0, x1, y1) => {
        const d = g.getImageData(x0, y0, x1 - x0, y1 - y0).data;
        let n = 0;
        for (let i = 0; i < d.length; i += 4) {
          const mx = Math.max(d[i], d[i + 1], d[i + 2]);
          const mn = Math.min(d[i], d[i + 1], d[i + 2]);
          if (mx - mn > 60) n += 1;
        }
        return n;
      };
      // Left panel ~330 px, top bar ~30 px, bottom panel 260 px (src/app/mod.rs).
      return { view: count(340, 40, 1000, 450), plot: count(340, 470, 1270, 715) };
    }, png.toString('base64'));
    result.coloured_pixels = counts;
    if (counts.view < 500) fail(`the 3D view looks empty (${counts.view} coloured pixels)`);
    if (counts.plot < 200) fail(`the plot looks empty (${counts.plot} coloured pixels)`);

    // Downloads: the run's histories as CSV, the window as PNG.
    s = await status();
    const [csv] = await Promise.all([page.waitForEvent('download', { timeout: 20000 }), press(s.csv, 'CSV')]);
    const csvPath = path.join(out, csv.suggestedFilename());
    await csv.saveAs(csvPath);
    const lines = fs.readFileSync(csvPath, 'utf8').trim().split('\n');
    result.csv = { file: csv.suggestedFilename(), lines: lines.length, header: lines[0].slice(0, 60) };
    if (!csv.suggestedFilename().endsWith('-history.csv')) fail(`CSV named ${csv.suggestedFilename()}`);
    if (!(lines.length > 12 && lines[0].startsWith('t_s,front_m,'))) fail(`CSV: ${lines.length} lines, header ${lines[0]}`);
    const [shotDl] = await Promise.all([page.waitForEvent('download', { timeout: 30000 }), press(s.png, 'PNG')]);
    const pngPath = path.join(out, shotDl.suggestedFilename());
    await shotDl.saveAs(pngPath);
    const pngBytes = fs.readFileSync(pngPath);
    result.png = { file: shotDl.suggestedFilename(), bytes: pngBytes.length };
    if (!(pngBytes.length > 10000 && pngBytes.subarray(1, 4).toString() === 'PNG')) {
      fail(`PNG download: ${pngBytes.length} bytes`);
    }

    // A scenario from disk: a bad one shows its error in the UI, a good one loads.
    const bad = path.join(out, 'bad.toml');
    fs.writeFileSync(bad, 'kind = "beam"\n[beam]\nspan = -3.0\n');
    await page.setInputFiles('#tiedarch-file', bad);
    s = await waitStatus('the bad scenario\'s message', (s) => (s.message ?? '').startsWith('bad.toml:'), 10000);
    result.bad_toml_message = s.message;
    await page.setInputFiles('#tiedarch-file', path.join(root, 'assets/scenarios/beam.toml'));
    s = await waitStatus('the beam scenario', (s) => s.message === 'Loaded beam.toml.'
      && (s.status === 'playing' || s.status === 'paused' || s.status === 'finished'), 60000);
  }
  await page.close();

  // The passage alone (no curves), played at the slider's top rate and far beyond it:
  // its steps per second from the page's own clock (data-now-ms), from its 12th step to
  // its end or 4 s on; and the solver's own steps/s readings meanwhile (their median).
  for (const rate of [10, 1000]) {
    page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
    listen(page);
    await page.goto(`http://127.0.0.1:${port}/?${['paused', 'curves=off', `rate=${rate}`, query].filter(Boolean).join('&')}`);
    s = await waitStatus('the bridge (paused, no curves)', (s) => s.status === 'paused', 120000);
    const box = await page.locator('#tiedarch-canvas').boundingBox();
    const [x, y, w, h] = (s.play ?? '').split(',').map(Number);
    await page.mouse.click(box.x + x + w / 2, box.y + y + h / 2);
    const a = await waitStatus('12 steps played', (s) => Number(s.steps) >= 12, 60000);
    const readings = [];
    const perFrame = frames();
    let b = a;
    const t0 = Date.now();
    while (b.status === 'playing' && Date.now() - t0 < 4000) {
      await page.waitForTimeout(50);
      b = await status();
      if (b.status === 'playing') perFrame.add(b);
      const r = Number(b.stepsPerSecond);
      if (b.status === 'playing' && r > 0) readings.push(r);
    }
    readings.sort((p, q) => p - q);
    const steps = Number(b.steps) - Number(a.steps);
    const seconds = (Number(b.nowMs) - Number(a.nowMs)) / 1000;
    const played = {
      rate,
      steps,
      steps_per_second: steps / seconds,
      sim_seconds_per_second: (Number(b.time) - Number(a.time)) / seconds,
      readings_median: readings[Math.floor(readings.length / 2)] ?? 0,
      frame: perFrame.medians(),
    };
    result[`playing_rate_${rate}`] = played;
    if (!(Number.isFinite(played.steps_per_second) && played.steps_per_second > 0)) {
      fail(`playing at rate ${rate}: steps/s not finite: ${JSON.stringify(played)}`);
    }
    await page.close();
  }
  result.wall_ms = Date.now() - started;
} catch (e) {
  fail(String(e?.stack ?? e));
} finally {
  await browser.close();
  server.close();
  log.end();
}
if (consoleErrors.length) fail(`console errors: ${JSON.stringify(consoleErrors.slice(0, 5))}`);
console.log(JSON.stringify(result));
if (failures.length) {
  console.log(`0 passed, ${failures.length} failed`);
  process.exit(1);
}
console.log('1 passed, 0 failed');

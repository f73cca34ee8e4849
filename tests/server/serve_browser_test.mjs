// `phasespace serve` in a real browser: Debian's chromium, headless, driven by puppeteer-core
// (npm, installed into the build folder by scripts/test.sh and .ci/run).
//   node serve_browser_test.mjs PHASESPACE WORKDIR EULER_SCENE FIVE_SCHEMES_SCENE
// ($SERVE_SCREENSHOT: where to write a screenshot of the page)
// Exit 0 pass, 1 fail, 77 skipped (no chromium). Prints the slider-to-image latency p50/p95 at
// 1280x720 (five-schemes figure); no assertion on speed.
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { browserOrSkip, check, failures } from '../browser_harness.mjs';

const [exe, workDir, sceneFile, fiveSchemes] = process.argv.slice(2);
const screenshot = process.env.SERVE_SCREENSHOT;
const launch = browserOrSkip();

fs.rmSync(workDir, { recursive: true, force: true });
fs.mkdirSync(workDir, { recursive: true });
const downloads = path.join(workDir, 'downloads');
fs.mkdirSync(downloads);

// the server, on a free port; its first stdout line is the URL
const server = spawn(exe, ['serve', '--port', '0', sceneFile, fiveSchemes],
                     { stdio: ['ignore', 'pipe', 'inherit'] });
const serverExit = new Promise((resolve) => server.on('exit', (code, signal) => resolve({ code, signal })));
const url = await new Promise((resolve, reject) => {
  let out = '';
  server.stdout.on('data', (d) => {
    out += d;
    const nl = out.indexOf('\n');
    if (nl >= 0) resolve(out.slice(0, nl).trim());
  });
  server.on('exit', () => reject(new Error('serve ended before printing its URL')));
});
const base = url.slice(0, url.indexOf('/?token='));
check(/^http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]{32}$/.test(url), `one URL with a token: ${url}`);

// a request without the token is refused
const refused = await fetch(base + '/api/scenes');
const refusedBody = await refused.json();
check(refused.status === 403 && refusedBody.ok === false, `without the token: ${refused.status} ${refusedBody.error}`);

const browser = await launch();
try {
  const page = await browser.newPage();
  page.on('pageerror', (e) => console.log(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') console.log(`page console: ${m.text()}`); });
  await page.setViewport({ width: 1280, height: 720, deviceScaleFactor: 1 });
  const cdp = await page.createCDPSession();
  await cdp.send('Page.setDownloadBehavior', { behavior: 'allow', downloadPath: downloads });
  await page.goto(url);
  const idle = () => page.waitForFunction(() => window.phasespace.idle, { timeout: 60000 });
  await page.waitForFunction(() => window.phasespace.renders >= 1, { timeout: 60000 });
  await idle();
  check(await page.evaluate(() => location.search === ''), 'the token left the address bar');

  await page.select('#size', '800x600');
  await page.waitForFunction(() => window.phasespace.renders >= 2, { timeout: 60000 });
  await idle();

  // the coloured ink's horizontal extent in the image on screen (the orbit: no legend)
  const extent = () => page.evaluate(() => {
    const img = document.getElementById('image');
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let lo = c.width, hi = -1;
    for (let y = 0; y < c.height; y++) {
      for (let x = 0; x < c.width; x++) {
        const i = 4 * (y * c.width + x);
        const r = d[i], gg = d[i + 1], b = d[i + 2];
        if (Math.max(r, gg, b) - Math.min(r, gg, b) > 80) { lo = Math.min(lo, x); hi = Math.max(hi, x); }
      }
    }
    return { width: img.naturalWidth, height: img.naturalHeight, extent: hi - lo + 1 };
  });
  const moveDt = async (value) => {
    const before = await page.evaluate(() => window.phasespace.renders);
    await page.evaluate((v) => {
      const s = document.getElementById('control-sim.dt');
      s.value = v;
      s.dispatchEvent(new Event('input', { bubbles: true }));
    }, value);
    await page.waitForFunction((n) => window.phasespace.renders > n && window.phasespace.idle,
                               { timeout: 60000 }, before);
  };
  await moveDt(500);
  const small = await extent();
  await moveDt(700);
  const large = await extent();
  check(small.width === 800 && small.height === 600, `the image is the figure size: ${small.width}x${small.height}`);
  check(large.extent > 1.5 * small.extent,
        `forward Euler reaches further as dt grows: ${small.extent} px at slider 500, ${large.extent} px at 700`);

  // a dragged slider: only the newest value is rendered
  const rendersBefore = await page.evaluate(() => window.phasespace.renders);
  await page.evaluate(() => {
    const s = document.getElementById('control-sim.dt');
    for (let v = 600; v < 640; v++) {
      s.value = v;
      s.dispatchEvent(new Event('input', { bubbles: true }));
    }
  });
  await page.waitForFunction((n) => window.phasespace.renders > n && window.phasespace.idle,
                             { timeout: 60000 }, rendersBefore);
  const dragged = await page.evaluate(() => window.phasespace.renders) - rendersBefore;
  const controls = await page.evaluate(async () =>
    (await (await fetch(`/api/controls?client=${document.getElementById('download-png').href.split('=')[1]}`)).json()));
  const expectedDt = Number((0.01 / 30 * Math.pow(900, 639 / 1000)).toPrecision(4));
  check(dragged <= 2 && Math.abs(controls.controls.dt - expectedDt) < 1e-12,
        `40 slider moves, ${dragged} render(s), the last at dt = ${controls.controls.dt} (expected ${expectedDt})`);

  // a broken scene: the error inline at its line and column
  const good = await page.$eval('#text', (t) => t.value);
  const lines = good.split('\n');
  const kLine = lines.findIndex((l) => l.startsWith('k = ')) + 1;
  lines[kLine - 1] = 'k = -3';
  await page.evaluate((text) => {
    const t = document.getElementById('text');
    t.value = text;
    t.dispatchEvent(new Event('input', { bubbles: true }));
  }, lines.join('\n'));
  await page.waitForFunction(() => !document.getElementById('error').hidden, { timeout: 60000 });
  const err = await page.evaluate(() => ({
    text: document.getElementById('error').textContent,
    line: Number(document.getElementById('marks').dataset.line),
    marked: document.querySelector('#marks .err-line .err-col')?.textContent,
  }));
  check(err.line === kLine && err.text.startsWith(`line ${kLine}, column 5: serve-euler.toml:${kLine}:5: model.k`) &&
        err.marked === '-3', `inline error: "${err.text}", line ${err.line} marked at "${err.marked}"`);
  await page.evaluate((text) => {
    const t = document.getElementById('text');
    t.value = text;
    t.dispatchEvent(new Event('input', { bubbles: true }));
  }, good);
  await page.waitForFunction(() => document.getElementById('error').hidden && window.phasespace.idle,
                             { timeout: 60000 });

  // play: the server pushes the animation's frames (Server-Sent Events) to the end, in order
  const scrubMax = await page.$eval('#scrub', (e) => Number(e.max));
  await page.click('#play');
  await page.waitForFunction(() => window.phasespace.played !== null, { timeout: 60000 });
  const played = await page.evaluate(() => ({ ...window.phasespace, latencies: 0, timings: 0 }));
  const ks = played.frames.map((f) => f.frame);
  check(ks.length >= 2 && ks[0] === 0 && ks.at(-1) === scrubMax && ks.every((k, i) => i === 0 || k > ks[i - 1]) &&
        !played.playing && played.frame === scrubMax &&
        await page.evaluate(() => document.getElementById('play').textContent.includes('play')),
        `play: ${ks.length} frames pushed, 0 ... ${ks.at(-1)} in order (of ${scrubMax + 1}), then stopped ` +
        `(${JSON.stringify({ first: ks[0], playing: played.playing, frame: played.frame, end: played.played })})`);
  // pause part way: the stream ends, the scrubber stays where it was
  await page.click('#play');
  await page.waitForFunction(() => window.phasespace.frames.length >= 2, { timeout: 60000 });
  await page.click('#play');
  const pausedAt = await page.evaluate(() => window.phasespace.frame);
  check(!(await page.evaluate(() => window.phasespace.playing)) && pausedAt < scrubMax,
        `pause stops the stream at frame ${pausedAt} (of ${scrubMax + 1})`);
  // the scrubber: frame 12 of 31 shows t = 12/30 s
  await page.evaluate(() => {
    const s = document.getElementById('scrub');
    s.value = 12;
    s.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await page.waitForFunction(() => window.phasespace.frame === 12 && window.phasespace.idle, { timeout: 60000 });
  const scrubLabel = await page.$eval('#scrub-time', (e) => e.textContent);
  check(scrubLabel === '0.4 s', `the scrubber at frame 12 shows t = ${scrubLabel}`);
  await moveDt(700);  // a change renders the still again
  check(await page.evaluate(() => window.phasespace.frame === -1), 'a change shows the still again');

  // download the PNG and the scene; `phasespace render` of the scene gives the same bytes
  await page.click('#download-png');
  await page.click('#download-scene');
  const pngPath = path.join(downloads, 'serve-euler.png'), tomlPath = path.join(downloads, 'serve-euler.toml');
  for (let i = 0; i < 600 && !(fs.existsSync(pngPath) && fs.existsSync(tomlPath)); i++)
    await new Promise((r) => setTimeout(r, 50));
  check(fs.existsSync(pngPath) && fs.existsSync(tomlPath), 'PNG and scene downloaded');
  const rendered = path.join(workDir, 'rendered.png');
  execFileSync(exe, ['render', tomlPath, '-o', rendered], { stdio: ['ignore', 'ignore', 'inherit'] });
  const same = fs.readFileSync(rendered).equals(fs.readFileSync(pngPath));
  check(same, `phasespace render of the downloaded scene gives the downloaded PNG byte for byte (${fs.statSync(pngPath).size} bytes)`);

  // GIF and PDF: the bytes `phasespace animate` / `render` write of the downloaded scene
  await page.click('#download-gif');
  await page.click('#download-pdf');
  const gifPath = path.join(downloads, 'serve-euler.gif'), pdfPath = path.join(downloads, 'serve-euler.pdf');
  for (let i = 0; i < 1200 && !(fs.existsSync(gifPath) && fs.existsSync(pdfPath)); i++)
    await new Promise((r) => setTimeout(r, 50));
  const animated = path.join(workDir, 'animated.gif'), vector = path.join(workDir, 'rendered.pdf');
  execFileSync(exe, ['animate', tomlPath, '-o', animated], { stdio: ['ignore', 'ignore', 'inherit'] });
  execFileSync(exe, ['render', tomlPath, '-o', vector], { stdio: ['ignore', 'ignore', 'inherit'] });
  check(fs.existsSync(gifPath) && fs.readFileSync(gifPath).equals(fs.readFileSync(animated)),
        'the GIF download is `phasespace animate` of the downloaded scene, byte for byte');
  check(fs.existsSync(pdfPath) && fs.readFileSync(pdfPath).equals(fs.readFileSync(vector)),
        'the PDF download is `phasespace render -o x.pdf` of the downloaded scene, byte for byte');

  // the force law: a selector and its parameters' sliders, written into the editor
  const rendersForce = await page.evaluate(() => window.phasespace.renders);
  await page.select('[id="control-model.force"]', 'duffing');
  await page.waitForFunction((n) => window.phasespace.renders > n && window.phasespace.idle &&
                             document.getElementById('control-model.params.beta'), { timeout: 60000 }, rendersForce);
  const rendersBeta = await page.evaluate(() => window.phasespace.renders);
  await page.evaluate(() => {
    const s = document.getElementById('control-model.params.beta');
    s.value = 750;
    s.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await page.waitForFunction((n) => window.phasespace.renders > n && window.phasespace.idle &&
                             document.getElementById('text').value.includes('beta = '), { timeout: 60000 }, rendersBeta);
  const edited = await page.$eval('#text', (t) => t.value);
  const beta = /params = \{ beta = ([\d.]+) \}/.exec(edited);
  check(edited.includes('force = "duffing"') && beta && Number(beta[1]) === 3,
        `the editor shows the force law and beta = ${beta && beta[1]} (slider 750 of 0 ... 4)`);
  // the editor's text is a scene that renders as the controls did
  const rendersText = await page.evaluate(() => window.phasespace.renders);
  await page.evaluate(() => {
    const t = document.getElementById('text');
    t.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await page.waitForFunction((n) => window.phasespace.renders > n && window.phasespace.idle, { timeout: 60000 }, rendersText);
  const applied = await page.evaluate(async () => (await (await fetch(
    `/api/controls?client=${document.getElementById('download-png').href.split('=')[1]}`)).json()));
  check(applied.controls.force === 'duffing' && applied.controls.params[0].value === 3 &&
        await page.evaluate(() => document.getElementById('error').hidden),
        'the editor text, applied, is the same duffing scene (beta 3)');

  // latency at 1280x720, the five-schemes figure
  await page.select('#scene', '1');
  await page.waitForFunction(() => window.phasespace.idle && document.getElementById('download-png').download === 'five-schemes.png',
                             { timeout: 60000 });
  await page.select('#size', '1280x720');
  await page.waitForFunction(() => window.phasespace.idle && document.getElementById('image').naturalWidth === 1280,
                             { timeout: 60000 });
  const latencies = [], serverMs = { parse: 0, queue: 0, render: 0, encode: 0 };
  for (let i = 0; i < 30; i++) {
    await moveDt(450 + 5 * i);
    latencies.push(await page.evaluate(() => window.phasespace.latencies.at(-1)));
    const t = await page.evaluate(() => window.phasespace.timings.at(-1));
    for (const k of Object.keys(serverMs)) serverMs[k] += (t[k] || 0) / 30;
  }
  latencies.sort((a, b) => a - b);
  const q = (p) => latencies[Math.min(latencies.length - 1, Math.floor(p * latencies.length))];
  console.log(`latency slider input -> image decoded, five-schemes at 1280x720, 30 moves: ` +
              `p50 ${q(0.5).toFixed(1)} ms, p95 ${q(0.95).toFixed(1)} ms (max ${latencies.at(-1).toFixed(1)} ms); ` +
              `server means: scene checks ${serverMs.parse.toFixed(1)}, queue ${serverMs.queue.toFixed(1)}, render ${serverMs.render.toFixed(1)}, ` +
              `PNG ${serverMs.encode.toFixed(1)} ms`);
  if (screenshot) {
    await page.setViewport({ width: 1280 + 400, height: 720 + 60, deviceScaleFactor: 1 });
    await page.select('#size', 'fit');
    await page.waitForFunction(() => window.phasespace.idle, { timeout: 60000 });
    await page.screenshot({ path: screenshot });
    console.log(`screenshot: ${screenshot}`);
  }
} catch (e) {
  check(false, `browser session: ${e.stack || e}`);
} finally {
  await browser.close();
}

server.kill('SIGTERM');
const end = await serverExit;
check(end.code === 0, `SIGTERM stops the server with exit code 0 (got ${end.code ?? end.signal})`);
process.exit(failures() ? 1 : 0);

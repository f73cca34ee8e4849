// `phasespace golden review` in a real browser: Debian's chromium, headless, driven by
// puppeteer-core (npm, installed into build/puppeteer by scripts/test.sh and .ci/run).
//   node review_browser_test.mjs PHASESPACE WORKDIR
// The review tool's views show the pixels they claim (side by side, diff, blink, onion skin,
// swipe), zoom stays in sync across the views, j/k move between cases, f shows failed only,
// and the approve button writes the kept actual image as the baseline, and a frames case's kept
// hash file and changed keyframe image as its baselines.
// Exit 0 pass, 1 fail, 77 skipped (no chromium).
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { browserOrSkip, check, failures } from '../browser_harness.mjs';

const [exe, workDir] = process.argv.slice(2);
const launch = browserOrSkip();

// three cases: "a" against the render of another scheme (pixels differ), "s" against a
// narrower render (size mismatch), "p" against its own render (passes), "f" a frames case whose
// animation's scheme changed after its baselines were written (every frame differs)
fs.rmSync(workDir, { recursive: true, force: true });
fs.mkdirSync(workDir, { recursive: true });
const scene = (file, scheme, width) => fs.writeFileSync(path.join(workDir, file),
  `[figure]\nwidth = ${width}\nheight = 120\n[sim]\nschemes = ["${scheme}"]\ndt = 0.01\nduration = 2\n`);
scene('a.toml', 'forward-euler', 160);
scene('other.toml', 'backward-euler', 160);
scene('narrow.toml', 'forward-euler', 150);
const render = (s, out) => execFileSync(exe, ['render', path.join(workDir, s), '-o', path.join(workDir, out)]);
render('other.toml', 'a.png');
render('narrow.toml', 's.png');
render('a.toml', 'p.png');
const orbit = (scheme) => fs.writeFileSync(path.join(workDir, 'orbit.toml'),
  `[figure]\nwidth = 160\nheight = 120\n[sim]\nschemes = ["${scheme}"]\ndt = 0.01\nduration = 3\n` +
  '[animation]\nfps = 2\nframes = 6\n');
fs.writeFileSync(path.join(workDir, 'manifest.toml'),
  '[[case]]\nname = "a"\nscene = "a.toml"\n[[case]]\nname = "s"\nscene = "a.toml"\n' +
  '[[case]]\nname = "p"\nscene = "a.toml"\n' +
  '[[case]]\nname = "f"\nscene = "orbit.toml"\nframes = "all"\nkeyframes = [2]\n');
const report = path.join(workDir, 'report');
// f's baselines from forward Euler (CI unset: ctest's CI=1 would refuse to write them)
orbit('forward-euler');
execFileSync(exe, ['golden', 'run', path.join(workDir, 'manifest.toml'), '--report', path.join(workDir, 'first'),
  '--filter', 'f', '--update', 'missing'], { stdio: 'pipe', env: { ...process.env, CI: '' } });
const firstHashes = fs.readFileSync(path.join(workDir, 'f.frames.sha256'), 'utf8');
const firstKeyframe = fs.readFileSync(path.join(workDir, 'f.frame-2.png'));
orbit('symplectic-euler');

const server = spawn(exe, ['golden', 'review', path.join(workDir, 'manifest.toml'), '--report', report,
  '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
const serverExit = new Promise((resolve) => server.on('exit', (code, signal) => resolve({ code, signal })));
const url = await new Promise((resolve, reject) => {
  let out = '';
  server.stdout.on('data', (d) => {
    out += d;
    const m = out.match(/^(http:\/\/\S+)\n/m);
    if (m) resolve(m[1]);
  });
  server.on('exit', () => reject(new Error(`golden review ended before printing its URL:\n${out}`)));
});
const base = url.slice(0, url.indexOf('/?token='));
check(/^http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]{32}$/.test(url), `one URL with a token: ${url}`);
const refused = await fetch(base + '/');
check(refused.status === 403, `without the token: ${refused.status}`);
const refusedApprove = await fetch(base + '/api/approve', { method: 'POST', body: '{"case":"a"}' });
check(refusedApprove.status === 403, `approve without the token: ${refusedApprove.status}`);

const browser = await launch();
try {
  const page = await browser.newPage();
  page.on('pageerror', (e) => check(false, `page error: ${e.message}`));
  await page.setViewport({ width: 1280, height: 900, deviceScaleFactor: 1 });
  await page.goto(url);
  await page.evaluate(() => window.phasespaceReview.ready);
  const R = (f, ...args) => page.evaluate(f, ...args);
  check(await R(() => window.phasespaceReview.cases.map((c) => `${c.name}:${c.kind}`).join(' ')) === 'a:pixels s:size-mismatch f:pixels',
        'the failed cases, with their kinds');
  const kinds = await R(() => document.getElementById('rv-kinds').textContent);
  check(kinds.includes('differing pixels (2): a, f') && kinds.includes('size mismatch (1): s'),
        `failures clustered by kind: ${kinds}`);

  // a pixel where expected and actual differ, and the three images' colours there
  const probe = await R(() => {
    const c = window.phasespaceReview.cases[0];
    const read = (img) => {
      const k = document.createElement('canvas');
      k.width = img.naturalWidth; k.height = img.naturalHeight;
      const g = k.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, k.width, k.height).data;
    };
    const e = read(c.images.expected), a = read(c.images.actual), d = read(c.images.diff);
    for (let i = 0; i < e.length; i += 4) {
      if (e[i] !== a[i] || e[i + 1] !== a[i + 1] || e[i + 2] !== a[i + 2]) {
        const at = i / 4;
        const px = (b) => [b[i], b[i + 1], b[i + 2], b[i + 3]];
        return { x: at % c.width, y: Math.floor(at / c.width), e: px(e), a: px(a), d: px(d) };
      }
    }
    return null;
  });
  check(probe !== null, `a differing pixel: ${JSON.stringify(probe)}`);
  const same = (p, q) => JSON.stringify(p) === JSON.stringify(q);
  const pixel = (k) => R((k, x, y) => window.phasespaceReview.pixel(0, k, x, y), k, probe.x, probe.y);
  check(same(await pixel(0), probe.e) && same(await pixel(1), probe.a) && same(await pixel(2), probe.d),
        'side by side: expected, actual and diff views show their images');

  await page.keyboard.press('5');
  check(await R(() => window.phasespaceReview.cases[0].mode) === 'diff' && same(await pixel(0), probe.d) &&
        !same(probe.d, probe.e), `key 5: the diff view (${await pixel(0)})`);
  await page.keyboard.press('4');
  await R(() => window.phasespaceReview.blink(0, 0));
  const blink0 = await pixel(0);
  await R(() => window.phasespaceReview.blink(0, 1));
  const blink1 = await pixel(0);
  check(same(blink0, probe.e) && same(blink1, probe.a), 'key 4: blink alternates expected and actual');

  const slide = (v) => R((v) => {
    const s = window.phasespaceReview.cases[0].slider;
    s.value = String(v);
    s.dispatchEvent(new Event('input'));
  }, v);
  await page.keyboard.press('3');
  await slide(0);
  const onion0 = await pixel(0);
  await slide(100);
  const onion100 = await pixel(0);
  await slide(50);
  const onion50 = await pixel(0);
  const between = onion50.slice(0, 3).every((v, i) => Math.abs(v - (probe.e[i] + probe.a[i]) / 2) <= 2);
  check(same(onion0, probe.e) && same(onion100, probe.a) && between,
        `key 3: onion skin, the opacity slider blends actual over expected (${onion50})`);

  await page.keyboard.press('2');
  const width = await R(() => window.phasespaceReview.cases[0].width);
  await slide(Math.min(100, Math.ceil((probe.x + 2) * 100 / width)));
  const leftOfSplit = await pixel(0);
  await slide(Math.max(0, Math.floor((probe.x - 2) * 100 / width)));
  const rightOfSplit = await pixel(0);
  check(same(leftOfSplit, probe.e) && same(rightOfSplit, probe.a),
        'key 2: the swipe slider moves the split between expected and actual');

  // zoom on the expected view: the actual and diff views follow
  await page.keyboard.press('1');
  const box = await R((x, y) => {
    const k = window.phasespaceReview.cases[0].canvases[0];
    const r = k.getBoundingClientRect();
    return { x: r.left + (x + 0.5) * r.width / k.width, y: r.top + (y + 0.5) * r.height / k.height };
  }, probe.x, probe.y);
  await page.mouse.move(box.x, box.y);
  await page.mouse.wheel({ deltaY: -100 });
  await page.mouse.wheel({ deltaY: -100 });
  const synced = await R(() => {
    const c = window.phasespaceReview.cases[0];
    const views = [c.images.expected, c.images.actual, c.images.diff];
    return c.canvases.every((canvas, k) => {
      const ref = document.createElement('canvas');
      ref.width = canvas.width; ref.height = canvas.height;
      const g = ref.getContext('2d');
      g.imageSmoothingEnabled = false;
      g.setTransform(c.zoom, 0, 0, c.zoom, -c.ox * c.zoom, -c.oy * c.zoom);
      g.drawImage(views[k], 0, 0);
      const want = g.getImageData(0, 0, ref.width, ref.height).data;
      const got = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
      return want.every((v, i) => v === got[i]);
    }) && Math.abs(c.zoom - 1.5625) < 1e-9;
  });
  check(synced, 'the wheel zooms every view of the case by the same transform (1.25^2)');
  check(same(await pixel(1), probe.a), 'the pixel under the pointer stays under it');

  // the first cluster button zooms onto the largest cluster of differing pixels
  const cluster = await R(() => {
    const c = window.phasespaceReview.cases[0];
    if (!c.clusters.length) return null;
    window.phasespaceReview.jumpToCluster(0, 0);
    const [x, y, w, h] = c.clusters[0];
    const cx = c.ox + c.width / (2 * c.zoom), cy = c.oy + c.height / (2 * c.zoom);
    // the box with a 4-pixel margin fills the view, at 1x to 16x
    const fits = Math.max(1, Math.min(16, c.width / (w + 8), c.height / (h + 8)));
    return { zoom: c.zoom, box: [x, y, w, h], fits: Math.abs(c.zoom - fits) < 1e-9,
             centred: Math.abs(cx - (x + w / 2)) < 1e-6 && Math.abs(cy - (y + h / 2)) < 1e-6 };
  });
  check(cluster && cluster.fits && cluster.centred, `a cluster button centres and zooms onto it (${JSON.stringify(cluster)})`);
  await R(() => window.phasespaceReview.fit(0));

  await page.keyboard.press('j');
  const next = await R(() => window.phasespaceReview.current);
  await page.keyboard.press('k');
  const back = await R(() => window.phasespaceReview.current);
  check(next === 1 && back === 0, `j/k: the next and previous case (${next}, ${back})`);

  await page.keyboard.press('f');
  const hidden = await R(() => [...document.querySelectorAll('tr[data-status]')].filter((r) => r.hidden)
    .map((r) => r.dataset.status).join(' '));
  check(hidden === 'passed', `f: show failed only hides the passing row (${hidden})`);

  // approve: the button writes the kept actual image as a's baseline
  await page.click('section[data-case="a"] .rv-approve');
  await page.waitForFunction(() => window.phasespaceReview.cases[0].approved ||
    window.phasespaceReview.cases[0].approveStatus.textContent.startsWith('not'), { timeout: 30000 });
  const status = await R(() => window.phasespaceReview.cases[0].approveStatus.textContent);
  check(status.startsWith('approved'), `the approve button: ${status}`);
  check(fs.readFileSync(path.join(workDir, 'a.png')).equals(fs.readFileSync(path.join(report, 'a.actual.png'))),
        'a.png is now the kept actual image');

  // approve the frames case: its kept hash file and changed keyframe become its baselines
  const keptHashes = fs.readFileSync(path.join(report, 'f.actual.frames.sha256'), 'utf8');
  const keptKeyframe = fs.readFileSync(path.join(report, 'f.frame-2.actual.png'));
  check(keptHashes !== firstHashes && !keptKeyframe.equals(firstKeyframe),
        'f kept a hash file and a keyframe image that differ from its baselines');
  await page.click('section[data-case="f"] .rv-approve');
  await page.waitForFunction(() => window.phasespaceReview.cases[2].approved ||
    window.phasespaceReview.cases[2].approveStatus.textContent.startsWith('not'), { timeout: 30000 });
  const fStatus = await R(() => window.phasespaceReview.cases[2].approveStatus.textContent);
  check(fStatus.startsWith('approved'), `the frames case's approve button: ${fStatus}`);
  check(fs.readFileSync(path.join(workDir, 'f.frames.sha256'), 'utf8') === keptHashes,
        'f.frames.sha256 is now the kept hash file');
  check(fs.readFileSync(path.join(workDir, 'f.frame-2.png')).equals(keptKeyframe),
        'f.frame-2.png is now the kept keyframe image');
} catch (e) {
  check(false, `browser session: ${e.stack || e}`);
} finally {
  await browser.close();
}

server.kill('SIGTERM');
const end = await serverExit;
check(end.code === 0, `SIGTERM stops golden review with exit code 0 (got ${end.code ?? end.signal})`);
// the next run passes the approved case
const again = spawn(exe, ['golden', 'run', path.join(workDir, 'manifest.toml'), '--report', report, '--filter', 'a',
  '--filter', 'f'],
  { stdio: ['ignore', 'pipe', 'inherit'] });
let againOut = '';
again.stdout.on('data', (d) => { againOut += d; });
const againCode = await new Promise((resolve) => again.on('exit', resolve));
check(againCode === 0 && againOut.includes('PASS    a: identical bytes') &&
      againOut.includes('PASS    f: pixel hashes match: 6 checked frames of 6'),
      `the next run passes a and f (${againCode}): ${againOut}`);
process.exit(failures() ? 1 : 0);

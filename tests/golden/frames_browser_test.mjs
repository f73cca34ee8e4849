// The frame strip of a frames case in report.html, in a real browser: Debian's chromium,
// headless, driven by puppeteer-core (npm, in build/puppeteer as for the review test).
//   node frames_browser_test.mjs PHASESPACE WORKDIR
// A 6-frame animation made to fail: the strip has one button per frame, all marked failed, the
// keyframe outlined; clicking a frame shows that frame's kept images in the case's views.
// Exit 0 pass, 1 fail, 77 skipped (no chromium).
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { browserOrSkip, check, failures } from '../browser_harness.mjs';

const [exe, workDir] = process.argv.slice(2);
const launch = browserOrSkip();

fs.rmSync(workDir, { recursive: true, force: true });
fs.mkdirSync(workDir, { recursive: true });
const scene = (scheme) => fs.writeFileSync(path.join(workDir, 'orbit.toml'),
  `[figure]\nwidth = 160\nheight = 120\n[sim]\nschemes = ["${scheme}"]\ndt = 0.01\nduration = 3\n` +
  '[animation]\nfps = 2\nframes = 6\n');
scene('forward-euler');
const manifest = path.join(workDir, 'manifest.toml');
fs.writeFileSync(manifest, '[[case]]\nname = "orbit"\nscene = "orbit.toml"\nframes = "all"\nkeyframes = [2]\n');
const report = path.join(workDir, 'report');
const run = (...more) => {
  try {
    // CI unset: ctest runs with CI=1, under which --update missing writes nothing
    execFileSync(exe, ['golden', 'run', manifest, '--report', report, ...more],
      { stdio: 'pipe', env: { ...process.env, CI: '' } });
    return 0;
  } catch (e) {
    return e.status;
  }
};
check(run('--update', 'missing') === 0, 'the baselines are written');
scene('symplectic-euler');
check(run() === 1, 'another scheme fails');

const browser = await launch();
try {
  const page = await browser.newPage();
  page.on('pageerror', (e) => check(false, `page error: ${e.message}`));
  await page.goto(pathToFileURL(path.join(report, 'report.html')).href);
  await page.evaluate(() => window.phasespaceReview.ready);
  const R = (f, ...args) => page.evaluate(f, ...args);
  const strip = await R(() => [...document.querySelectorAll('.strip button[data-frame]')]
    .map((b) => `${b.dataset.frame}:${b.className}`).join(' '));
  check(strip === '1:frame failed shown rv-frame-current 2:frame failed key shown 3:frame failed shown ' +
    '4:frame failed shown 5:frame failed shown 6:frame failed shown', `the strip: ${strip}`);
  const start = await R(() => [window.phasespaceReview.cases[0].frame,
    [...document.querySelectorAll('.strip .rv-frame-current')].map((b) => b.dataset.frame).join()]);
  check(JSON.stringify(start) === '[1,"1"]', `the views start on the first failing frame (${start})`);
  // the RGBA of every pixel of frame k's kept image of `role`, decoded by the browser
  const kept = (k, role) => R((k, role) => {
    const img = document.querySelector(`.frame-images [data-frame="${k}"] img[data-frame-role="${role}"]`);
    if (!img) return null;
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return [...g.getImageData(0, 0, c.width, c.height).data];
  }, k, role);
  const a1 = await kept(1, 'actual'), a2 = await kept(2, 'actual'), a4 = await kept(4, 'actual');
  check(a1 && a2 && a4 && (await kept(2, 'expected')) && (await kept(2, 'diff')) && !(await kept(4, 'expected')),
    'kept: every failing frame\'s actual, the keyframe\'s expected and diff too');
  // a pixel where frames 2 and 4 differ
  let at = -1;
  for (let i = 0; i < a2.length; i += 4) {
    if (a2[i] !== a4[i] || a2[i + 1] !== a4[i + 1] || a2[i + 2] !== a4[i + 2]) { at = i; break; }
  }
  check(at >= 0, `frames 2 and 4 differ at pixel ${at / 4}`);
  const x = (at / 4) % 160, y = Math.floor(at / 4 / 160);
  const view = (k) => R((k, x, y) => window.phasespaceReview.pixel(0, k, x, y), k, x, y);
  const px = (data) => JSON.stringify(data.slice(at, at + 4));
  for (const k of [2, 4]) {
    await page.click(`.strip button[data-frame="${k}"]`);
    await page.waitForFunction((k) => window.phasespaceReview.cases[0].frame === k, {}, k);
    const shown = JSON.stringify(await view(1));
    check(shown === px(k === 2 ? a2 : a4), `a click on frame ${k}: the actual view shows it (${shown})`);
    const current = await R(() => [...document.querySelectorAll('.strip .rv-frame-current')].map((b) => b.dataset.frame).join());
    check(current === String(k), `frame ${k} is marked current (${current})`);
  }
  const expectedView = JSON.stringify(await view(0));
  check(expectedView === JSON.stringify([0, 0, 0, 0]), `frame 4 has no expected image: an empty view (${expectedView})`);
  await page.click('.strip button[data-frame="2"]');
  await page.waitForFunction(() => window.phasespaceReview.cases[0].frame === 2);
  check(JSON.stringify(await view(0)) === px(await kept(2, 'expected')), 'the keyframe: its expected image in the expected view');
} catch (e) {
  check(false, `browser session: ${e.stack || e}`);
} finally {
  await browser.close();
}
process.exit(failures() ? 1 : 0);

// What the browser tests share (tests/golden/*_browser_test.mjs, tests/server/serve_browser_test.mjs):
// Debian's chromium, puppeteer-core from the build folder (PUPPETEER_DIR; scripts/test.sh and
// .ci/run install it), and ok/FAIL lines counted for the exit code.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';

/// What starts the headless browser: chromium ($CHROMIUM, else Debian's) driven by
/// puppeteer-core from $PUPPETEER_DIR. Called first, before the test sets anything up: exits 77
/// (ctest's skip) without chromium, 1 (a failure) without puppeteer-core.
export function browserOrSkip() {
  const chromium = process.env.CHROMIUM ||
    ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => fs.existsSync(p));
  if (!chromium) {
    console.log('SKIP: chromium is not installed (Debian: apt-get install chromium)');
    process.exit(77);
  }
  const pdir = process.env.PUPPETEER_DIR;
  let puppeteer;
  try {
    puppeteer = createRequire(path.join(pdir, 'package.json'))('puppeteer-core');
  } catch (e) {
    console.error(`FAIL: puppeteer-core is not installed in PUPPETEER_DIR=${pdir} ` +
                  `(scripts/test.sh installs it: npm install puppeteer-core@24): ${e.message}`);
    process.exit(1);
  }
  return () => puppeteer.launch({
    executablePath: chromium, headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
  });
}

let failed = 0;
/// Prints "ok  WHAT" or "FAIL WHAT" and counts the failures.
export function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failed++;
}
/// The failures counted so far.
export function failures() { return failed; }

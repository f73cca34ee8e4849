#!/usr/bin/env node
// Checks `phasespace compare` against the real pixelmatch 7.x on generated image pairs: the
// differing-pixel count, the anti-aliased count and the overlay diff image must be identical.
//
//   PIXELMATCH_DIR=/tmp/pm node tests/compare/pixelmatch_check.mjs PHASESPACE_EXE WORK_DIR
//
// PIXELMATCH_DIR is a folder with node_modules/pixelmatch (and its dependency pngjs) in it,
// e.g. after `npm install pixelmatch@7` there. Exits 0 when all agree, 1 on a disagreement,
// 77 (skipped) when PIXELMATCH_DIR is unset or holds no pixelmatch 7.
import {spawnSync} from 'node:child_process';
import fs from 'node:fs';
import {createRequire} from 'node:module';
import path from 'node:path';
import {pathToFileURL} from 'node:url';

const SKIP = 77;
const [exe, work] = process.argv.slice(2);
if (!exe || !work) {
    console.error('usage: pixelmatch_check.mjs PHASESPACE_EXE WORK_DIR');
    process.exit(2);
}
const dir = process.env.PIXELMATCH_DIR;
if (!dir) {
    console.log('SKIP: PIXELMATCH_DIR is not set (a folder where `npm install pixelmatch@7` ran)');
    process.exit(SKIP);
}
const pmDir = path.join(dir, 'node_modules', 'pixelmatch');
let pixelmatch, PNG, version;
try {
    version = JSON.parse(fs.readFileSync(path.join(pmDir, 'package.json'), 'utf8')).version;
    pixelmatch = (await import(pathToFileURL(path.join(pmDir, 'index.js')).href)).default;
    PNG = createRequire(path.join(pmDir, 'package.json'))('pngjs').PNG;
} catch (e) {
    console.log(`SKIP: no usable pixelmatch under ${dir}/node_modules (${e.message})`);
    process.exit(SKIP);
}
if (!version.startsWith('7.')) {
    console.log(`SKIP: pixelmatch ${version} under ${dir}; this check is for 7.x`);
    process.exit(SKIP);
}
const [minor] = version.split('.').slice(1).map(Number);
const hasCheckerboardOption = minor >= 2;  // 7.2 added `checkerboard: false` (white)
fs.mkdirSync(work, {recursive: true});

// Deterministic pseudo-random numbers (mulberry32).
function rng(seed) {
    return () => {
        seed = (seed + 0x6D2B79F5) | 0;
        let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
        t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
        return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
    };
}
const clamp = v => Math.max(0, Math.min(255, Math.round(v)));

function image(w, h, f) {
    const data = new Uint8Array(w * h * 4);
    for (let y = 0; y < h; y++) {
        for (let x = 0; x < w; x++) {
            const c = f(x, y);
            data.set([clamp(c[0]), clamp(c[1]), clamp(c[2]), clamp(c[3] ?? 255)], (y * w + x) * 4);
        }
    }
    return {width: w, height: h, data};
}

// An anti-aliased line from (x0, y0) to (x1, y1) of width ~1.5 px, over `bg`.
function line(w, h, x0, y0, x1, y1, ink, bg) {
    return image(w, h, (x, y) => {
        const dx = x1 - x0, dy = y1 - y0, len = Math.hypot(dx, dy);
        const t = Math.max(0, Math.min(1, ((x - x0) * dx + (y - y0) * dy) / (len * len)));
        const d = Math.hypot(x - (x0 + t * dx), y - (y0 + t * dy));
        const cover = Math.max(0, Math.min(1, 1.25 - d));
        return [0, 1, 2, 3].map(c => bg[c] + (ink[c] - bg[c]) * cover);
    });
}

function perturb(img, seed, amount, probability) {
    const r = rng(seed), data = Uint8Array.from(img.data);
    for (let i = 0; i < data.length; i++) {
        if (r() < probability) data[i] = clamp(data[i] + (r() * 2 - 1) * amount);
    }
    return {width: img.width, height: img.height, data};
}

const white = [255, 255, 255, 255], black = [0, 0, 0, 255];
const gradient = (w, h) => image(w, h, (x, y) => [x * 255 / w, y * 255 / h, 128 + 60 * Math.sin(x / 3)]);
const noise = (w, h, seed, alpha) => {
    const r = rng(seed);
    return image(w, h, () => [r() * 255, r() * 255, r() * 255, alpha ? r() * 255 : 255]);
};
const blocks = (w, h, shift) => image(w, h, (x, y) => {
    const on = ((x - shift) >> 3) % 3 === 0 && (y >> 2) % 2 === 0 && x >= shift;
    return on ? [20, 40, 160] : [250, 250, 240];
});

const cases = [];
const add = (name, a, b) => cases.push({name, a, b});
add('gradient-noise', gradient(64, 48), perturb(gradient(64, 48), 1, 12, 0.3));
add('gradient-sparse', gradient(97, 31), perturb(gradient(97, 31), 2, 60, 0.02));
add('aa-line-shift-1px', line(80, 60, 5, 5, 70, 50, black, white), line(80, 60, 6, 5, 71, 50, black, white));
add('aa-line-shift-half', line(80, 60, 5, 55, 75, 8, black, white), line(80, 60, 5.5, 55, 75.5, 8, black, white));
add('aa-line-colour', line(64, 64, 2, 30, 60, 34, [200, 30, 30, 255], [240, 240, 250, 255]),
    line(64, 64, 2, 31, 60, 35, [200, 30, 30, 255], [240, 240, 250, 255]));
add('aa-line-alpha', line(50, 40, 3, 3, 45, 35, [0, 0, 255, 255], [0, 0, 0, 0]),
    line(50, 40, 4, 3, 46, 35, [0, 0, 255, 255], [0, 0, 0, 0]));
add('blocks-shift', blocks(72, 40, 0), blocks(72, 40, 1));
add('noise-vs-noise', noise(33, 17, 3, false), noise(33, 17, 4, false));
add('noise-alpha', noise(40, 30, 5, true), perturb(noise(40, 30, 5, true), 6, 40, 0.2));
add('alpha-only', image(20, 20, (x, y) => [100, 150, 200, 255 - x * 10]), image(20, 20, (x, y) => [100, 150, 200, 255 - y * 10]));
add('transparent-rgb', image(16, 16, (x) => [x * 16, 0, 0, 0]), image(16, 16, (x, y) => [0, y * 16, 0, 0]));
add('semi-transparent', image(300, 40, (x, y) => [x % 256, 90, y * 6, 128]), image(300, 40, (x, y) => [x % 256, 90, y * 6 + 3, 140]));
add('tiny-1x1', image(1, 1, () => [0, 0, 0]), image(1, 1, () => [255, 255, 255]));
add('tiny-3x2', noise(3, 2, 7, false), noise(3, 2, 8, false));
add('column-1x9', line(1, 9, 0, 0, 0, 4, black, white), line(1, 9, 0, 1, 0, 5, black, white));
add('row-9x1', gradient(9, 1), perturb(gradient(9, 1), 9, 90, 0.5));
add('identical', gradient(40, 40), gradient(40, 40));
add('large-sparse', gradient(400, 300), perturb(gradient(400, 300), 10, 30, 0.01));

const options = [
    {},
    {threshold: 0},
    {threshold: 0.05},
    {threshold: 0.3},
    {threshold: 1},
    {includeAA: true},
    {threshold: 0.2, includeAA: true, alpha: 0.5},
    {alpha: 1, aaColor: [0, 128, 255], diffColor: [10, 20, 30], diffColorAlt: [0, 255, 0]},
];
if (hasCheckerboardOption) options.push({checkerboard: false}, {checkerboard: false, threshold: 0});

function args(o) {
    const a = [];
    if (o.threshold !== undefined) a.push('--threshold', String(o.threshold));
    if (o.includeAA) a.push('--include-aa');
    if (o.alpha !== undefined) a.push('--alpha', String(o.alpha));
    if (o.aaColor) a.push('--aa-color', o.aaColor.join(','));
    if (o.diffColor) a.push('--diff-color', o.diffColor.join(','));
    if (o.diffColorAlt) a.push('--diff-color-alt', o.diffColorAlt.join(','));
    if (o.checkerboard === false) a.push('--alpha-background', 'white');
    return a;
}

function writePng(file, img) {
    const png = new PNG({width: img.width, height: img.height});
    png.data.set(img.data);
    fs.writeFileSync(file, PNG.sync.write(png));
}

let failures = 0, checks = 0, totalDiff = 0, totalAA = 0;
for (const c of cases) {
    const fa = path.join(work, `${c.name}-a.png`), fb = path.join(work, `${c.name}-b.png`);
    writePng(fa, c.a);
    writePng(fb, c.b);
    // Compare what pixelmatch's own CLI would see: the PNGs as pngjs decodes them.
    const a = PNG.sync.read(fs.readFileSync(fa)), b = PNG.sync.read(fs.readFileSync(fb));
    for (const o of options) {
        const output = new Uint8Array(a.data.length);
        const expected = pixelmatch(a.data, b.data, output, a.width, a.height, o);
        const aa = o.includeAA ? 0 : countColour(output, o.aaColor ?? [255, 255, 0]);
        totalDiff += expected;
        totalAA += aa;
        const diffFile = path.join(work, `${c.name}-diff.png`);
        const run = spawnSync(exe, ['compare', fa, fb, '--json', '--diff', diffFile, ...args(o)],
                              {encoding: 'utf8'});
        const label = `${c.name} ${JSON.stringify(o)}`;
        checks++;
        if (run.status !== (expected ? 1 : 0)) {
            fail(label, `exit ${run.status}, expected ${expected ? 1 : 0}; stderr: ${run.stderr}`);
            continue;
        }
        const r = JSON.parse(run.stdout);
        if (r.diff_pixels !== expected) fail(label, `diff_pixels ${r.diff_pixels}, pixelmatch ${expected}`);
        if (r.aa_pixels !== aa) fail(label, `aa_pixels ${r.aa_pixels}, pixelmatch ${aa}`);
        const ours = PNG.sync.read(fs.readFileSync(diffFile)).data;
        const bad = firstDifference(ours, output);
        if (bad >= 0) {
            fail(label, `diff image differs at pixel ${bad / 4}: ours ${[...ours.slice(bad, bad + 4)]}, ` +
                        `pixelmatch ${[...output.slice(bad, bad + 4)]}`);
        }
    }
}

function countColour(data, [r, g, bl]) {
    let n = 0;
    for (let i = 0; i < data.length; i += 4) n += +(data[i] === r && data[i + 1] === g && data[i + 2] === bl);
    return n;
}
function firstDifference(p, q) {
    if (p.length !== q.length) return 0;
    for (let i = 0; i < p.length; i++) if (p[i] !== q[i]) return i - (i % 4);
    return -1;
}
function fail(label, why) {
    failures++;
    console.log(`MISMATCH ${label}: ${why}`);
}

console.log(`pixelmatch ${version}: ${checks - failures} of ${checks} comparisons agree ` +
            `(${cases.length} image pairs x ${options.length} option sets; pixelmatch counted ` +
            `${totalDiff} differing and ${totalAA} anti-aliased pixels in all)`);
process.exit(failures ? 1 : 0);

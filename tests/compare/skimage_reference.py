#!/usr/bin/python3
"""Makes the test images of tests/compare/skimage/ and the values scikit-image gives for them.

Run once with Debian's python3-skimage (0.19) from the repository's root:
    /usr/bin/python3 tests/compare/skimage_reference.py
It writes the PNG pairs and tests/compare/skimage/expected.json, both committed; the C++ test
(tests/compare/ssim_test.cpp) reads them and requires phasespace's values to agree to 1e-6.

SSIM: structural_similarity(..., gaussian_weights=True, sigma=1.5, use_sample_covariance=False,
data_range=255, channel_axis=2) of the R, G, B channels composited over white (c a + 255 (1 - a),
a = A / 255), the mean over the channels. Images smaller than 11 px on a side (which skimage
refuses) use the same formulas with scipy.ndimage.gaussian_filter (mode 'reflect', truncate 3.5),
averaged over the whole map. Delta E: skimage.color.deltaE_ciede2000 of rgb2lab of RGB pairs.
"""
import json
import os

import numpy as np
from PIL import Image
from scipy.ndimage import gaussian_filter
from skimage.color import deltaE_ciede2000, rgb2lab
from skimage.metrics import structural_similarity

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "skimage")
GOLDEN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "golden", "baselines",
                      "default")
rng = np.random.default_rng(20261222)


def over_white(rgba):
    a = rgba[..., 3:4].astype(np.float64) / 255.0
    return rgba[..., :3].astype(np.float64) * a + 255.0 * (1.0 - a)


def ssim_skimage(p, q):
    return structural_similarity(p, q, gaussian_weights=True, sigma=1.5,
                                 use_sample_covariance=False, data_range=255, channel_axis=2)


def ssim_small(p, q):
    """The same formulas for images below 11 px: reflect borders, mean of the whole map."""
    c1, c2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2
    values = []
    for c in range(3):
        x, y = p[..., c], q[..., c]
        f = lambda v: gaussian_filter(v, sigma=1.5, truncate=3.5, mode="reflect")
        ux, uy = f(x), f(y)
        vx, vy, vxy = f(x * x) - ux * ux, f(y * y) - uy * uy, f(x * y) - ux * uy
        s = ((2 * ux * uy + c1) * (2 * vxy + c2)) / ((ux ** 2 + uy ** 2 + c1) * (vx + vy + c2))
        values.append(s.mean())
    return float(np.mean(values))


def save(name, rgba):
    Image.fromarray(rgba.astype(np.uint8), "RGBA").save(os.path.join(HERE, name))


def opaque(rgb):
    return np.dstack([rgb, np.full(rgb.shape[:2], 255)]).clip(0, 255).astype(np.uint8)


def pairs():
    h, w = 48, 64
    yy, xx = np.mgrid[0:h, 0:w]
    grad = np.dstack([xx * 4, yy * 5, (xx + yy) * 2]).astype(np.float64)
    yield "gradient-noise", opaque(grad), opaque(grad + rng.normal(0, 12, grad.shape).round())
    # a thin dark line, shifted by one pixel, odd size
    h, w = 61, 97
    a = np.full((h, w, 3), 250.0)
    b = a.copy()
    a[:, 40:42] = (20, 40, 200)
    b[:, 41:43] = (20, 40, 200)
    a[30, :] = (200, 30, 30)
    b[31, :] = (200, 30, 30)
    yield "shifted-lines", opaque(a), opaque(b)
    # semi-transparent pixels: alpha changes the colour over white
    h, w = 30, 40
    base = rng.integers(0, 256, (h, w, 4))
    other = base.copy()
    other[..., 3] = (other[..., 3] * 0.7).round()
    yield "alpha", base.astype(np.uint8), other.astype(np.uint8)
    # one pixel differs in a 160x120 figure-like image (most windows are skipped)
    h, w = 120, 160
    a = np.full((h, w, 3), 255.0)
    a[20:100, 30:130] = (30, 120, 220)
    b = a.copy()
    b[60, 80] = (0, 0, 0)
    yield "one-pixel", opaque(a), opaque(b)
    # random noise against other random noise: SSIM near 0
    h, w = 23, 37
    yield "noise", opaque(rng.integers(0, 256, (h, w, 3))), opaque(rng.integers(0, 256, (h, w, 3)))
    # a crop of a rendered golden figure against itself shifted by one pixel
    fig = np.asarray(Image.open(os.path.join(GOLDEN, "phase-plane.png")).convert("RGBA"))
    y0, x0 = fig.shape[0] // 3, fig.shape[1] // 3
    yield "figure-shift", fig[y0:y0 + 90, x0:x0 + 140], fig[y0 + 1:y0 + 91, x0 + 1:x0 + 141]
    # smaller than the window: the whole map with reflected borders
    yield "small-9x7", opaque(rng.integers(0, 256, (7, 9, 3))), opaque(rng.integers(0, 256, (7, 9, 3)))
    yield "small-1x12", opaque(rng.integers(0, 256, (12, 1, 3))), opaque(rng.integers(0, 256, (12, 1, 3)))


def main():
    os.makedirs(HERE, exist_ok=True)
    out = {"ssim": [], "delta_e": []}
    for name, a, b in pairs():
        save(name + ".a.png", a)
        save(name + ".b.png", b)
        # read back what was written: the test reads the same files
        a = np.asarray(Image.open(os.path.join(HERE, name + ".a.png")).convert("RGBA"))
        b = np.asarray(Image.open(os.path.join(HERE, name + ".b.png")).convert("RGBA"))
        p, q = over_white(a), over_white(b)
        small = min(p.shape[0], p.shape[1]) < 11
        value = ssim_small(p, q) if small else float(ssim_skimage(p, q))
        out["ssim"].append({"name": name, "ssim": value,
                            "by": "scipy gaussian_filter (reflect)" if small else "skimage"})
    colours = [((255, 0, 0), (250, 5, 5)), ((0, 0, 0), (3, 3, 3)), ((255, 255, 255), (250, 250, 245)),
               ((12, 200, 90), (14, 196, 95)), ((0, 0, 255), (255, 255, 0)),
               ((128, 128, 128), (129, 127, 128)), ((70, 30, 160), (60, 40, 150)),
               ((1, 2, 3), (4, 1, 0)), ((200, 180, 20), (200, 180, 21))]
    for c1, c2 in colours:
        lab1 = rgb2lab(np.array([[c1]], dtype=np.float64) / 255.0)
        lab2 = rgb2lab(np.array([[c2]], dtype=np.float64) / 255.0)
        out["delta_e"].append({"a": list(c1), "b": list(c2),
                               "lab_a": [float(v) for v in lab1[0, 0]],
                               "delta_e": float(deltaE_ciede2000(lab1, lab2)[0, 0])})
    with open(os.path.join(HERE, "expected.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()

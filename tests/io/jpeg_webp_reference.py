#!/usr/bin/python3
"""Makes the JPEG and WebP test files of tests/io/jpeg_webp/ and, next to each, the RGBA8 pixels
Pillow decodes from it as a PNG (NAME.jpg -> NAME.jpg.png). Run once from the repository's root
with Debian's python3-pil (libjpeg-turbo 2.1 and libwebp 1.2 underneath):
    /usr/bin/python3 tests/io/jpeg_webp_reference.py
The C++ test (tests/io/image_file_tests.cpp) decodes the files and requires Pillow's pixels.
"""
import os

import numpy as np
from PIL import Image

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "jpeg_webp")
rng = np.random.default_rng(7)


def picture(w, h, alpha=False):
    y, x = np.mgrid[0:h, 0:w]
    rgb = np.dstack([x * 255 // max(w - 1, 1), y * 255 // max(h - 1, 1), (x * y) % 256])
    rgb = (rgb + rng.integers(-20, 20, rgb.shape)).clip(0, 255)
    a = (x * 255 // max(w - 1, 1)) if alpha else np.full((h, w), 255)
    return np.dstack([rgb, a]).astype(np.uint8)


def main():
    os.makedirs(HERE, exist_ok=True)
    files = []
    p = picture(37, 23)
    Image.fromarray(p[..., :3], "RGB").save(os.path.join(HERE, "rgb-420.jpg"), quality=85)
    Image.fromarray(p[..., :3], "RGB").save(os.path.join(HERE, "rgb-444-progressive.jpg"),
                                            quality=95, subsampling=0, progressive=True)
    Image.fromarray(p[..., 0], "L").save(os.path.join(HERE, "grey.jpg"), quality=90)
    files += ["rgb-420.jpg", "rgb-444-progressive.jpg", "grey.jpg"]
    q = picture(29, 17, alpha=True)
    Image.fromarray(q, "RGBA").save(os.path.join(HERE, "lossless-alpha.webp"), lossless=True)
    Image.fromarray(q[..., :3], "RGB").save(os.path.join(HERE, "lossy.webp"), quality=80)
    files += ["lossless-alpha.webp", "lossy.webp"]
    for f in files:
        Image.open(os.path.join(HERE, f)).convert("RGBA").save(os.path.join(HERE, f + ".png"))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Vector figures (`render -o fig.pdf|fig.svg`): real text, embedded fonts, page sizes, handouts,
deterministic bytes, errors, rasterised panels, and the same geometry as the PNG (SSIM of the
rasterised PDF and SVG against the PNG, and a pixel fact of the figure on the rasterised PDF).

    vector_cli_test.py --phasespace EXE --source DIR CASE [ARG]

One case per ctest test (tests/app/CMakeLists.txt). Needs poppler-utils (pdftotext, pdffonts,
pdfinfo, pdftoppm), librsvg2-bin (rsvg-convert) and libxml2-utils (xmllint).
"""
import argparse
import json
import math
import os
import pathlib
import re
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

ARGS = None
TMP = None


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


def run(args, env=None, ok=True):
    e = dict(os.environ)
    e.pop("SOURCE_DATE_EPOCH", None)
    if env:
        e.update(env)
    p = subprocess.run(args, capture_output=True, text=False, env=e)
    if ok and p.returncode != 0:
        fail(f"{' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr.decode(errors='replace')}")
    return p


def phasespace(*args, env=None, ok=True):
    return run([ARGS.phasespace, *map(str, args)], env=env, ok=ok)


def scene(name):
    return pathlib.Path(ARGS.source) / "assets" / "scenes" / name


def write_scene(name, text):
    path = TMP / name
    path.write_text(text)
    return path


def pdftotext(pdf, page=None):
    args = ["pdftotext", "-raw"]
    if page:
        args += ["-f", str(page), "-l", str(page)]
    return run(args + [str(pdf), "-"]).stdout.decode()


def pdfinfo(pdf):
    out = run(["pdfinfo", str(pdf)]).stdout.decode()
    return dict(line.split(":", 1) for line in out.splitlines() if ":" in line)


def load_rgb(path):
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.float64)


def ssim(png_a, png_b):
    """phasespace compare's SSIM (its box-window SSIM, src/compare/metrics.*)."""
    p = phasespace("compare", png_a, png_b, "--json", "--threshold", "1", ok=False)
    if p.returncode not in (0, 1):
        fail("compare: " + p.stderr.decode(errors="replace"))
    return json.loads(p.stdout.decode())["ssim"]


def rasterise_pdf(pdf, w, h, out_stem):
    run(["pdftoppm", "-png", "-singlefile", "-scale-to-x", str(w), "-scale-to-y", str(h),
         str(pdf), str(out_stem)])
    return pathlib.Path(str(out_stem) + ".png")


def rasterise_svg(svg, w, h, out):
    run(["rsvg-convert", "-w", str(w), "-h", str(h), "-b", "none", "-o", str(out), str(svg)])
    return out


def png_size(path):
    with Image.open(path) as im:
        return im.size


# --- cases --------------------------------------------------------------------------------

def case_text():
    """The title, axis labels and tick labels are real text; Greek, scripts and minus signs
    survive as characters."""
    pdf = TMP / "five.pdf"
    phasespace("render", scene("five-schemes.toml"), "-o", pdf)
    text = pdftotext(pdf)
    for want in ["Five time integrators on one spring", "position q [m]", "velocity", "[m/s]",
                 "Forward Euler", "Symplectic Euler", "\u0394t = 0.01 s"]:
        check(want in text, f"pdftotext lacks {want!r}:\n{text[:2000]}")
    check(re.search(r"(^|\s)[\u2212-]?1(\.0)?(\s|$)", text), "no tick label 1 in the text")
    # every glyph class of the figures: Greek, sub/superscripts, the minus sign, the dot accent
    s = write_scene("glyphs.toml", """
[figure]
title = "\\\\lambda \\\\Delta t = 0.1 s, \\\\omega_0^2 = k/m, E_{kin} \\\\minus 3, \\\\dot{q}"
width = 640
height = 360
[sim]
schemes = ["forward-euler"]
dt = 0.1
duration = 1.0
""")
    pdf2 = TMP / "glyphs.pdf"
    phasespace("render", s, "-o", pdf2)
    t2 = pdftotext(pdf2)
    for want in ["\u0394t", "\u03c9", "\u2212", "\u03bb", "kin", "k/m"]:
        check(want in t2, f"pdftotext lacks {want!r}: {t2[:400]!r}")


def case_fonts():
    """pdffonts lists DejaVu Sans, embedded as a subset."""
    pdf = TMP / "five.pdf"
    phasespace("render", scene("five-schemes.toml"), "-o", pdf)
    out = run(["pdffonts", str(pdf)]).stdout.decode().splitlines()
    rows = [line for line in out[2:] if line.strip()]
    check(rows, "pdffonts lists no font")
    for line in rows:
        name = line.split()[0]
        check(re.match(r"^[A-Z]{6}\+DejaVuSans", name), f"not a DejaVu Sans subset: {line}")
        fields = line.split()
        check(fields[-5] == "yes" and fields[-4] == "yes", f"not embedded as a subset: {line}")


def case_page_size():
    """The page is figure.size (presets too), else width x height at 0.75 pt a px."""
    pdf = TMP / "beamer.pdf"
    phasespace("render", scene("five-schemes.toml"), "--preset", "beamer", "-o", pdf)
    size = pdfinfo(pdf)["Page size"]
    w, h = map(float, re.findall(r"[\d.]+", size)[:2])
    check(abs(w - 12.8 / 2.54 * 72) < 0.01 and abs(h - 7.2 / 2.54 * 72) < 0.01, size)
    s = write_scene("sized.toml", '[figure]\nsize = "3in x 2in"\ndpi = 192\n'
                    '[sim]\nschemes = ["forward-euler"]\ndt = 0.1\nduration = 1.0\n')
    pdf2 = TMP / "sized.pdf"
    phasespace("render", s, "-o", pdf2)
    w, h = map(float, re.findall(r"[\d.]+", pdfinfo(pdf2)["Page size"])[:2])
    check(abs(w - 216) < 0.01 and abs(h - 144) < 0.01, f"{w} x {h}")
    png = TMP / "sized.png"
    phasespace("render", s, "-o", png)
    check(png_size(png) == (576, 384), f"3in x 2in at 192 dpi: {png_size(png)}")
    pdf3 = TMP / "px.pdf"
    phasespace("render", scene("five-schemes.toml"), "--width", "800", "--height", "400",
               "-o", pdf3)
    w, h = map(float, re.findall(r"[\d.]+", pdfinfo(pdf3)["Page size"])[:2])
    check(abs(w - 600) < 0.01 and abs(h - 300) < 0.01, f"{w} x {h}")


def case_svg():
    """The SVG parses as XML and renders at the PNG's size."""
    svg = TMP / "five.svg"
    phasespace("render", scene("five-schemes.toml"), "--scale", "0.5", "-o", svg)
    run(["xmllint", "--noout", str(svg)])
    png = TMP / "five.png"
    phasespace("render", scene("five-schemes.toml"), "--scale", "0.5", "-o", png)
    w, h = png_size(png)
    out = rasterise_svg(svg, w, h, TMP / "five-svg.png")
    check(png_size(out) == (w, h), "rsvg-convert size")
    value = ssim(png, out)
    print(f"five-schemes svg ssim {value:.4f}")
    check(value >= 0.97, f"SVG vs PNG SSIM {value}")


def case_handout():
    """Several scenes and -o x.pdf: one page per scene, in the order given."""
    names = ["five-schemes.toml", "energy.toml", "stability.toml"]
    pdf = TMP / "lecture.pdf"
    phasespace("render", *[scene(n) for n in names], "--scale", "0.5", "-o", pdf)
    check(pdfinfo(pdf)["Pages"].strip() == "3", pdfinfo(pdf)["Pages"])
    for page, name in enumerate(names, 1):
        alone = TMP / f"alone{page}.pdf"
        phasespace("render", scene(name), "--scale", "0.5", "-o", alone)
        check(pdftotext(pdf, page) == pdftotext(alone),
              f"page {page} is not {name}'s figure")


def case_deterministic():
    """Same scene, same bytes (PDF, SVG, a handout); a date only with SOURCE_DATE_EPOCH."""
    for ext in ["pdf", "svg"]:
        a, b = TMP / f"a.{ext}", TMP / f"b.{ext}"
        phasespace("render", scene("five-schemes.toml"), "-o", a)
        phasespace("render", scene("five-schemes.toml"), "-o", b)
        check(a.read_bytes() == b.read_bytes(), f"two {ext} renders differ")
    a, b = TMP / "h1.pdf", TMP / "h2.pdf"
    phasespace("render", scene("energy.toml"), scene("ensemble.toml"), "-o", a)
    phasespace("render", scene("energy.toml"), scene("ensemble.toml"), "-o", b)
    check(a.read_bytes() == b.read_bytes(), "two handouts differ")
    plain = (TMP / "a.pdf").read_bytes()
    check(b"CreationDate" not in plain and b"ModDate" not in plain, "a date without the epoch")
    dated = TMP / "dated.pdf"
    phasespace("render", scene("five-schemes.toml"), "-o", dated,
               env={"SOURCE_DATE_EPOCH": "1700000000"})
    info = pdfinfo(dated)
    check("2023" in info.get("CreationDate", ""), f"CreationDate {info.get('CreationDate')}")
    check("ModDate" in info, "no ModDate")
    p = phasespace("render", scene("five-schemes.toml"), "-o", TMP / "bad.pdf",
                   env={"SOURCE_DATE_EPOCH": "soon"}, ok=False)
    check(p.returncode == 2 and b"SOURCE_DATE_EPOCH" in p.stderr, p.stderr)
    check(not (TMP / "bad.pdf").exists(), "a partial file")


def case_errors():
    """Bad outputs: one line, the exit-code table, no partial file."""
    s = scene("five-schemes.toml")
    p = phasespace("render", s, "-o", TMP / "fig.eps", ok=False)
    check(p.returncode == 2 and b"-o" in p.stderr and b".eps" in p.stderr, p.stderr)
    p = phasespace("render", s, "--format", "svg", "-o", TMP / "fig.pdf", ok=False)
    check(p.returncode == 2 and b"--format" in p.stderr, p.stderr)
    p = phasespace("render", s, "--format", "eps", "-o", TMP, ok=False)
    check(p.returncode == 2 and b"--format" in p.stderr, p.stderr)
    p = phasespace("render", s, scene("energy.toml"), "-o", TMP / "two.svg", ok=False)
    check(p.returncode == 2 and b"two.svg" in p.stderr, p.stderr)
    blocker = TMP / "file"
    blocker.write_text("x")
    p = phasespace("render", s, "-o", blocker / "fig.pdf", ok=False)
    check(p.returncode == 4 and p.stderr.decode().count("\n") == 1, p.stderr)
    bad = write_scene("badsize.toml", '[figure]\nsize = "16 x 9"\n')
    p = phasespace("render", bad, "-o", TMP / "badsize.pdf", ok=False)
    check(p.returncode == 2 and b"badsize.toml:2:" in p.stderr and b"figure.size" in p.stderr,
          p.stderr)
    # folder output with --format: the scene stem and the format's extension
    folder = TMP / "out"
    phasespace("render", s, "--format", "svg", "-o", folder)
    check((folder / "five-schemes.svg").exists(), str(list(folder.iterdir())))
    check(not list(TMP.glob("**/*.tmp*")), "temporary files left")


def case_font_not_embeddable():
    """A font the layout reads (stb_truetype) but FreeType cannot load for cairo to embed (its
    'head' table's directory length cut below the 54 bytes FreeType requires; stb_truetype reads
    the table by its offset): the PNG renders, the PDF and SVG end with exit 3, one line, no
    file."""
    import struct
    data = bytearray((pathlib.Path(ARGS.source) / "assets" / "fonts" / "DejaVuSans.ttf").read_bytes())
    tables = struct.unpack(">H", data[4:6])[0]
    cut = 0
    for i in range(tables):
        at = 12 + 16 * i
        if data[at:at + 4] == b"head":
            check(struct.unpack(">I", data[at + 12:at + 16])[0] == 54, "head is not 54 bytes")
            data[at + 12:at + 16] = struct.pack(">I", 32)
            cut += 1
    check(cut == 1, "DejaVuSans.ttf has no head table")
    font = TMP / "short-head.ttf"
    font.write_bytes(bytes(data))
    s = scene("phase-plane.toml")
    phasespace("render", s, "--font", font, "-o", TMP / "fig.png")
    check((TMP / "fig.png").exists(), "the PNG was not written")
    for ext in ("pdf", "svg"):
        out = TMP / ("fig." + ext)
        p = phasespace("render", s, "--font", font, "-o", out, ok=False)
        err = p.stderr.decode()
        check(p.returncode == 3, f"{ext}: exit {p.returncode}: {err}")
        check(err.count("\n") == 1 and err.startswith("phasespace: "), err)
        check("cannot be embedded" in err and ext in err, err)
        check(not out.exists(), f"{out} was written")
    check(not list(TMP.glob("**/*.tmp*")), "temporary files left")


def case_interactive():
    """`render PATH` in an interactive session writes a PDF or SVG by the extension."""
    pdf, svg = TMP / "i.pdf", TMP / "i.svg"
    p = subprocess.run([ARGS.phasespace, "interactive", str(scene("five-schemes.toml"))],
                       input=f"render {pdf}\nrender {svg}\nquit\n".encode(), capture_output=True,
                       timeout=120)
    check(p.returncode == 0, p.stderr)
    check(pdf.read_bytes().startswith(b"%PDF-"), "not a PDF")
    check("Five time integrators on one spring" in pdftotext(pdf), "no title text")
    run(["xmllint", "--noout", str(svg)])


def case_raster():
    """The ensemble's dense panels are images inside a small PDF; raster = "never" draws them as
    vectors (a far larger file); axes and text stay vector either way."""
    pdf = TMP / "ensemble.pdf"
    phasespace("render", scene("ensemble.toml"), "-o", pdf)
    size = pdf.stat().st_size
    print(f"ensemble.pdf {size} bytes")
    check(size <= 2 * 1024 * 1024, f"ensemble PDF is {size} bytes")
    images = run(["pdfimages", "-list", str(pdf)]).stdout.decode().splitlines()[2:]
    check(len(images) == 2, f"expected two panel images:\n{images}")
    w0, h0 = map(int, images[0].split()[3:5])
    pdf2x = TMP / "ensemble2x.pdf"
    phasespace("render", scene("ensemble.toml"), "--scale", "2", "-o", pdf2x)
    images2x = run(["pdfimages", "-list", str(pdf2x)]).stdout.decode().splitlines()[2:]
    w1, h1 = map(int, images2x[0].split()[3:5])
    check(abs(w1 - 2 * w0) <= 2 and abs(h1 - 2 * h0) <= 2,
          f"images at the output resolution: {w0} x {h0} at scale 1, {w1} x {h1} at 2")
    check("Forward Euler" in pdftotext(pdf), "panel titles not text")
    text = scene("ensemble.toml").read_text() + 'raster = "never"\n'
    never = write_scene("ensemble-never.toml", text)
    pdf2 = TMP / "ensemble-never.pdf"
    phasespace("render", never, "-o", pdf2)
    images2 = run(["pdfimages", "-list", str(pdf2)]).stdout.decode().splitlines()[2:]
    check(not images2, f"raster = never made images: {images2}")
    check(pdf2.stat().st_size > size, "vector ensemble not larger")


def case_ssim(name):
    """The rasterised PDF against the PNG at its own size, light and dark theme: SSIM >= 0.97
    with poppler's cairo rasteriser (pdftocairo); with $PHASESPACE_VECTOR_SPLASH set, the SSIM
    through poppler's Splash rasteriser (pdftoppm, coarser antialiasing of thin lines and small
    text) is printed beside it."""
    results = []
    for theme in ["light", "dark"]:
        png = TMP / f"{theme}.png"
        pdf = TMP / f"{theme}.pdf"
        phasespace("render", scene(name), "--theme", theme, "-o", png)
        phasespace("render", scene(name), "--theme", theme, "-o", pdf)
        w, h = png_size(png)
        dpi = str(96 * w / round(float(re.findall(r"[\d.]+", pdfinfo(pdf)["Page size"])[0]) / 0.75))
        run(["pdftocairo", "-png", "-singlefile", "-r", dpi, str(pdf), str(TMP / f"{theme}-c")])
        value = ssim(png, TMP / f"{theme}-c.png")
        results.append((theme, value))
        print(f"{name} {theme} ssim {value:.4f}")
        if os.environ.get("PHASESPACE_VECTOR_SPLASH"):  # for the report, not a bar
            splash = ssim(png, rasterise_pdf(pdf, w, h, TMP / f"{theme}-s"))
            print(f"{name} {theme} ssim through pdftoppm {splash:.4f}")
    for theme, value in results:
        check(value >= 0.97, f"{name} {theme}: SSIM {value:.4f} < 0.97")


def case_pixel_fact():
    """On the rasterised PDF, forward Euler's orbit leaves the exact circle (its coloured pixels
    reach past 1.15 x the exact radius) and symplectic Euler's does not; the data -> pixel map
    comes from the PDF's own tick labels (pdftotext -bbox), not from phasespace."""
    radii = {}
    for scheme in ["forward-euler", "symplectic-euler"]:
        s = write_scene(f"{scheme}.toml", f"""
[figure]
width = 600
height = 600
[model]
m = 1.0
k = 1.0
[initial]
q0 = 1.0
v0 = 0.0
[sim]
schemes = ["{scheme}"]
dt = 0.05
duration = 6.0
[[panel]]
kind = "phase"
title = ""
x_limits = [-2, 2]
y_limits = [-2, 2]
overlays = ["exact"]
legend = false
""")
        pdf = TMP / f"{scheme}.pdf"
        phasespace("render", s, "-o", pdf)
        W, H = 600, 600
        raster = rasterise_pdf(pdf, W, H, TMP / f"{scheme}-r")
        info = pdfinfo(pdf)
        pw, ph = map(float, re.findall(r"[\d.]+", info["Page size"])[:2])
        html = run(["pdftotext", "-bbox", str(pdf), "-"]).stdout.decode()
        words = re.findall(r'<word xMin="([\d.]+)" yMin="([\d.]+)" xMax="([\d.]+)" '
                           r'yMax="([\d.]+)">([^<]*)</word>', html)
        numbers = []
        for x0, y0, x1, y1, w in words:
            try:
                v = float(w.replace("\u2212", "-"))
            except ValueError:
                continue
            numbers.append((v, float(x0) * W / pw, float(y0) * H / ph, float(x1) * W / pw,
                            float(y1) * H / ph))
        # the x tick labels share a row (their top), the y tick labels a right edge
        row = max({round(n[2]) for n in numbers},
                  key=lambda t: sum(round(n[2]) == t for n in numbers))
        xs = {n[0]: [((n[1] + n[3]) / 2, 0)] for n in numbers if round(n[2]) == row}
        rest = [n for n in numbers if round(n[2]) != row]
        col = max({round(n[3]) for n in rest}, key=lambda t: sum(round(n[3]) == t for n in rest))
        ys = {n[0]: [(0, (n[2] + n[4]) / 2)] for n in rest if round(n[3]) == col}
        check(len(xs) >= 3 and len(ys) >= 3, f"tick labels: x {xs} y {ys}")
        xv = sorted(xs)
        yv = sorted(ys)
        ax = np.polyfit(xv, [xs[v][0][0] for v in xv], 1)  # px = a v + b
        ay = np.polyfit(yv, [ys[v][0][1] for v in yv], 1)
        img = load_rgb(raster)
        r, g, b = img[..., 0], img[..., 1], img[..., 2]
        sat = (np.max(img, axis=2) - np.min(img, axis=2)) > 45  # scheme colours, not greys
        py, px = np.nonzero(sat)
        q = (px - ax[1]) / ax[0]
        v = (py - ay[1]) / ay[0]
        inside = (np.abs(q) < 1.95) & (np.abs(v) < 1.95)
        rad = np.hypot(q[inside], v[inside])  # omega = 1: the exact orbit is the unit circle
        check(rad.size > 100, f"{scheme}: no orbit pixels")
        radii[scheme] = float(np.percentile(rad, 99.5))
        print(f"{scheme}: 99.5th percentile radius {radii[scheme]:.3f}")
    # forward Euler: |amplification| = sqrt(1 + dt^2) per step, 120 steps: r = 1.161
    check(radii["forward-euler"] > 1.12, f"forward Euler stays inside: {radii}")
    check(radii["symplectic-euler"] < 1.08, f"symplectic Euler leaves the circle: {radii}")


def main():
    global ARGS, TMP
    parser = argparse.ArgumentParser()
    parser.add_argument("--phasespace", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("case")
    parser.add_argument("arg", nargs="?")
    ARGS = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="phasespace-vector-") as d:
        TMP = pathlib.Path(d)
        fn = globals()["case_" + ARGS.case]
        fn(ARGS.arg) if ARGS.arg else fn()
    print("ok")


if __name__ == "__main__":
    main()

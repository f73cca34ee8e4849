#!/usr/bin/env python3
"""Writes small PNGs covering every colour type, bit depth and interlacing the PNG reader
accepts (plus palette transparency and a gamma chunk) into the folder given, as the png fuzz
target's seeds. Odd sizes with asymmetric colours, written with the standard library only."""
import os
import struct
import sys
import zlib


def chunk(kind, data):
    return (struct.pack(">I", len(data)) + kind + data +
            struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))


def sample(x, y, c, depth):
    top = (1 << depth) - 1
    return (x * 7 + y * 13 + c * 29) % (top + 1)


CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}


def row_bytes(y, xs, colour, depth):
    """The packed samples of pixels xs of row y (MSB first for depths below 8)."""
    n = CHANNELS[colour]
    values = [sample(x, y, c, depth) for x in xs for c in range(n)]
    if colour == 3:
        values = [(x * 3 + y) % (1 << depth) for x in xs]
    if depth == 16:
        return b"".join(struct.pack(">H", v) for v in values)
    if depth == 8:
        return bytes(values)
    out, acc, bits = bytearray(), 0, 0
    for v in values:
        acc, bits = (acc << depth) | v, bits + depth
        if bits == 8:
            out.append(acc)
            acc, bits = 0, 0
    if bits:
        out.append(acc << (8 - bits))
    return bytes(out)


ADAM7 = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
         (0, 1, 1, 2)]


def png(width, height, colour, depth, interlace=False, filt=0, extra=b""):
    raw = bytearray()
    passes = ADAM7 if interlace else [(0, 0, 1, 1)]
    for x0, y0, dx, dy in passes:
        xs = list(range(x0, width, dx))
        if not xs:
            continue
        for y in range(y0, height, dy):
            raw.append(filt)  # the samples are stored as if unfiltered: any filter byte decodes
            raw += row_bytes(y, xs, colour, depth)
    ihdr = struct.pack(">IIBBBBB", width, height, depth, colour, 0, 0, 1 if interlace else 0)
    plte = b""
    if colour == 3:
        entries = 1 << depth
        plte = chunk(b"PLTE", b"".join(bytes((i * 37 % 256, i * 91 % 256, 255 - i * 17 % 256))
                                       for i in range(entries)))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + extra + plte +
            chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b""))


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    cases = {}
    for colour, depths in {0: (1, 2, 4, 8, 16), 2: (8, 16), 3: (1, 2, 4, 8), 4: (8, 16),
                           6: (8, 16)}.items():
        for depth in depths:
            cases[f"c{colour}-d{depth}"] = png(7, 5, colour, depth)
            cases[f"c{colour}-d{depth}-adam7"] = png(9, 11, colour, depth, interlace=True)
    for filt in range(1, 5):
        cases[f"c6-d8-filter{filt}"] = png(6, 5, 6, 8, filt=filt)
    body = png(5, 3, 3, 8)  # tRNS must follow PLTE: put before the IDAT
    at = body.index(b"IDAT") - 4
    cases["c3-d8-trns"] = body[:at] + chunk(b"tRNS", bytes(range(0, 256, 3))) + body[at:]
    cases["c2-d8-trns"] = png(4, 4, 2, 8, extra=chunk(b"tRNS", struct.pack(">HHH", 1, 2, 3)))
    cases["c0-d8-gama"] = png(3, 2, 0, 8, extra=chunk(b"gAMA", struct.pack(">I", 45455)))
    cases["c6-d8-1x1"] = png(1, 1, 6, 8)
    # the fast decoder's inputs: image data split over IDAT chunks with an ancillary chunk
    # between them, a palette with transparency and a wide image with every filter byte
    body = png(13, 6, 2, 8)
    at = body.index(b"IDAT") - 4
    length = struct.unpack(">I", body[at:at + 4])[0]
    data = body[at + 8:at + 8 + length]
    cases["c2-d8-split-idat"] = (body[:at] + chunk(b"IDAT", data[:5]) + chunk(b"tEXt", b"a\0b") +
                                 chunk(b"IDAT", data[5:11]) + chunk(b"IDAT", data[11:]) +
                                 body[at + 12 + length:])
    wide = bytearray()
    for y in range(5):
        wide.append(y)
        wide += bytes((x * 11 + y * 5) % 256 for x in range(4 * 40))
    cases["c6-d8-wide-filters"] = (b"\x89PNG\r\n\x1a\n" +
                                   chunk(b"IHDR", struct.pack(">IIBBBBB", 40, 5, 8, 6, 0, 0, 0)) +
                                   chunk(b"IDAT", zlib.compress(bytes(wide), 6)) +
                                   chunk(b"IEND", b""))
    for name, data in cases.items():
        with open(os.path.join(out, name + ".png"), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()

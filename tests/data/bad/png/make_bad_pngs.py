#!/usr/bin/env python3
"""Writes the bad PNGs of this folder (run from anywhere; the files are committed).

Each file is a small, hand-built variant of a valid 6x5 RGBA PNG, made with zlib only, so that
nothing here depends on the PNG code under test.
"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
SIGNATURE = b"\x89PNG\r\n\x1a\n"


def chunk(kind, data, crc=None):
    if crc is None:
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)


def ihdr(width, height, depth=8, colour=6):
    return chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, colour, 0, 0, 0))


def rows(width, height):
    raw = b""
    for y in range(height):
        raw += b"\x00" + bytes((x * 40, y * 50, 200, 255)[c] for x in range(width) for c in range(4))
    return raw


def png(width=6, height=5, idat=None, header=None):
    if idat is None:
        idat = zlib.compress(rows(width, height))
    if header is None:
        header = ihdr(width, height)
    return SIGNATURE + header + chunk(b"IDAT", idat) + chunk(b"IEND", b"")


def write(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


good = png()
write("good.png", good)
write("empty.png", b"")
write("not_a_png.png", b"this is a text file, not a PNG\n")
write("truncated_signature.png", SIGNATURE[:5])
write("truncated_half.png", good[: len(good) // 2])
write("truncated_no_iend.png", good[: -12])
flipped = bytearray(good)
flipped[len(good) - 20] ^= 0xFF  # inside IDAT: the CRC no longer matches
write("bad_crc.png", bytes(flipped))
write("bad_zlib.png", png(idat=b"\x78\x9c" + b"\xff" * 40))
write("short_pixels.png", png(idat=zlib.compress(rows(6, 5)[:20])))
write("zero_width.png", png(header=ihdr(0, 5)))
write("bad_bit_depth.png", png(header=ihdr(6, 5, depth=7)))
# 100000 x 100000 RGBA would be 40 GB decoded; the stream holds one row.
write("huge_dimensions.png",
      png(header=ihdr(100000, 100000), idat=zlib.compress(b"\x00" + b"\x00" * 400000)))
write("no_ihdr.png", SIGNATURE + chunk(b"IDAT", zlib.compress(rows(6, 5))) + chunk(b"IEND", b""))
write("garbage_after_signature.png", SIGNATURE + bytes(range(256)) * 4)

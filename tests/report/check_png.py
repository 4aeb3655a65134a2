#!/usr/bin/env python3
"""Checks that a PNG screenshot is not blank: enough non-white pixels (figures drawn at their size), several colours, and ink
in every horizontal band of the page (the figures go all the way down). Standard library only.
Usage: check_png.py FILE.png [BANDS]"""
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG file")
    pos, idat, width, height, ctype, depth = 8, b"", 0, 0, 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, ctype = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    if depth != 8 or ctype not in (2, 6):
        sys.exit(f"{path}: PNG colour type {ctype} depth {depth} not handled (8-bit RGB/RGBA only)")
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def main():
    path = sys.argv[1]
    bands = int(sys.argv[2]) if len(sys.argv) > 2 else 4
    width, height, bpp, rows = read_png(path)
    ink_rows, colours, ink = [], set(), 0
    for y, line in enumerate(rows):
        n = 0
        for x in range(0, width * bpp, bpp * 2):  # every other pixel: fast enough, same answer
            r, g, b = line[x], line[x + 1], line[x + 2]
            if r < 235 or g < 235 or b < 235:
                n += 1
                colours.add((r >> 4, g >> 4, b >> 4))
        ink += n
        ink_rows.append(n)
    share = ink / (len(rows) * ((width + 1) // 2))
    print(f"{path}: {width} x {height} px, {100 * share:.2f}% non-white, {len(colours)} colours")
    ok = True
    if share < 0.04:
        print("FAIL: almost blank (< 4% of the pixels are not white; the full page has ~7%)")
        ok = False
    if len(colours) < 6:
        print("FAIL: fewer than 6 colours: the plots' series are missing")
        ok = False
    step = height // bands
    for k in range(bands):
        band = sum(ink_rows[k * step:(k + 1) * step])
        if band == 0:
            print(f"FAIL: band {k + 1} of {bands} (rows {k * step}..{(k + 1) * step}) is empty")
            ok = False
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Enlarges a small RasterFlow PNG to show the pixel grid: each pixel becomes an S x S block,
the pixel boundaries are drawn dark, every pixel centre (i + 0.5, j + 0.5) is a dot, and the
segments given as x0,y0,x1,y1 (window coordinates in pixels, row 0 at the top) are drawn as
thin white lines over it, so a picture shows which pixels a line or triangle took and why.

    scripts/pixel-grid-picture.py IN.png OUT.png [--scale S] [--segment x0,y0,x1,y1 ...]

Standard library only (zlib): reads 8-bit RGB/RGBA PNGs as RasterFlow writes them."""
import argparse
import struct
import sys
import zlib


def read_png(path):
    data = open(path, 'rb').read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        sys.exit(f'{path}: not a PNG file')
    pos, idat, width, height, channels = 8, b'', 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b'IHDR':
            width, height, depth, colour = struct.unpack('>IIBB', body[:10])
            if depth != 8 or colour not in (2, 6):
                sys.exit(f'{path}: only 8-bit RGB or RGBA PNGs are read')
            channels = 3 if colour == 2 else 4
        elif kind == b'IDAT':
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def write_png(path, width, height, pixels):
    raw = b''.join(b'\x00' + bytes(v for p in row for v in p) for row in pixels)

    def chunk(kind, body):
        return struct.pack('>I', len(body)) + kind + body + struct.pack(
            '>I', zlib.crc32(kind + body) & 0xffffffff)

    png = (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', width, height, 8, 2, 0, 0, 0)) +
           chunk(b'IDAT', zlib.compress(raw, 9)) + chunk(b'IEND', b''))
    with open(path + '.tmp', 'wb') as f:
        f.write(png)
    import os
    os.replace(path + '.tmp', path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('input')
    ap.add_argument('output')
    ap.add_argument('--scale', type=int, default=16)
    ap.add_argument('--segment', action='append', default=[], help='x0,y0,x1,y1 in pixels')
    args = ap.parse_args()
    w, h, rows = read_png(args.input)
    s = args.scale
    out = [[rows[y // s][x // s] for x in range(w * s)] for y in range(h * s)]
    grid = (70, 70, 80)
    for y in range(h * s):
        for x in range(w * s):
            if x % s == 0 or y % s == 0:
                out[y][x] = grid
    for j in range(h):  # centres
        for i in range(w):
            cx, cy = i * s + s // 2, j * s + s // 2
            for dy in (-1, 0):
                for dx in (-1, 0):
                    out[cy + dy][cx + dx] = (160, 160, 170)
    for seg in args.segment:
        x0, y0, x1, y1 = (float(v) * s for v in seg.split(','))
        n = int(max(abs(x1 - x0), abs(y1 - y0)) * 2) + 1
        for k in range(n + 1):
            t = k / n
            x, y = int(x0 + t * (x1 - x0)), int(y0 + t * (y1 - y0))
            if 0 <= x < w * s and 0 <= y < h * s:
                out[y][x] = (255, 255, 255)
    write_png(args.output, w * s, h * s, out)


if __name__ == '__main__':
    main()

# pngink.py - the share of inked pixels (a channel below 150: dark or a
# saturated colour; the light grey grid, #b0b0b0, is not ink) over the plot area of a PNG (the central 65 % of the
# width from 25 %, 65 % of the height from 15 %: inside the frame, clear of
# the title, tick labels and border), for tests/gnuplot.sh.  Reads the PNG
# with the standard library only (zlib and the five row filters); 8-bit
# grey, RGB and RGBA without interlacing, as pngcairo writes them.
# Usage: python3 pngink.py FILE.png  ->  prints the share, e.g. 0.04010
import sys, zlib, struct
def read_png(path):
    d = open(path, 'rb').read()
    if d[:8] != b'\x89PNG\r\n\x1a\n':
        raise SystemExit('not a PNG')
    pos, idat = 8, b''
    while pos < len(d):
        ln, = struct.unpack('>I', d[pos:pos + 4])
        typ, body = d[pos + 4:pos + 8], d[pos + 8:pos + 8 + ln]
        if typ == b'IHDR':
            w, h, depth, ctype, _, _, lace = struct.unpack('>IIBBBBB', body)
        elif typ == b'IDAT':
            idat += body
        pos += 12 + ln
    if depth != 8 or lace != 0 or ctype not in (0, 2, 4, 6):
        raise SystemExit('unsupported PNG')
    bpp = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
    raw, stride = zlib.decompress(idat), w * bpp
    rows, prev, i = [], bytearray(stride), 0
    for y in range(h):
        f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        if f == 1:
            for x in range(bpp, stride): line[x] = (line[x] + line[x - bpp]) & 255
        elif f == 2:
            for x in range(stride): line[x] = (line[x] + prev[x]) & 255
        elif f == 3:
            for x in range(stride):
                a = line[x - bpp] if x >= bpp else 0
                line[x] = (line[x] + ((a + prev[x]) >> 1)) & 255
        elif f == 4:
            for x in range(stride):
                a = line[x - bpp] if x >= bpp else 0
                c = prev[x - bpp] if x >= bpp else 0
                b = prev[x]; p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line); prev = line
    return w, h, bpp, rows
w, h, bpp, rows = read_png(sys.argv[1])
x0, x1, y0, y1 = int(0.25 * w), int(0.90 * w), int(0.15 * h), int(0.80 * h)
ink = 0
for y in range(y0, y1):
    r = rows[y]
    for x in range(x0, x1):
        px = r[x * bpp:x * bpp + min(bpp, 3)]
        if min(px) < 150 if bpp >= 3 else px[0] < 150:
            ink += 1
print('%.5f' % (ink / float((x1 - x0) * (y1 - y0))))

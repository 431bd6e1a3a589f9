# pngink.py - the share of inked pixels (a channel below 150: dark or a
# saturated colour; the light grey grid, #b0b0b0, is not ink) over the plot area of a PNG (the central 65 % of the
# width from 25 %, 65 % of the height from 15 %: inside the frame, clear of
# the title, tick labels and border), for tests/gnuplot.sh.  Reads the PNG
# with the standard library only (zlib and the five row filters); 8-bit
# grey, RGB and RGBA without interlacing, as pngcairo writes them.
# Usage: python3 pngink.py FILE.png  ->  prints the share, e.g. 0.04010
#   --colour RRGGBB FILE.png: the share of the whole image within 40 of that
#     colour on every channel (a branch's colour present, e.g. 0072B2)
#   --extent FILE.png: "W H", the width and height of the box holding the
#     pixels of the largest run of columns and of rows that have coloured
#     pixels (a channel spread above 60: the cells of a map, never the
#     black or grey text), as shares of the image: a plot collapsed to a
#     strip is narrow there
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
def coloured(px):
    return max(px) - min(px) > 60
args = sys.argv[1:]
if args and args[0] == '--colour':
    want = [int(args[1][i:i + 2], 16) for i in (0, 2, 4)]
    w, h, bpp, rows = read_png(args[2])
    if bpp < 3:
        raise SystemExit('not a colour PNG')
    hit = 0
    for r in rows:
        for x in range(w):
            if all(abs(r[x * bpp + c] - want[c]) <= 40 for c in range(3)):
                hit += 1
    print('%.5f' % (hit / float(w * h)))
    sys.exit(0)
if args and args[0] == '--extent':
    w, h, bpp, rows = read_png(args[1])
    if bpp < 3:
        raise SystemExit('not a colour PNG')
    colx, coly = [0] * w, [0] * h
    for y in range(h):
        r = rows[y]
        for x in range(w):
            if coloured(r[x * bpp:x * bpp + 3]):
                colx[x] += 1
                coly[y] += 1
    # The longest run of columns (rows) with a coloured pixel in at least
    # 20 % of the rows (columns) that have any: the frame of cells, not the
    # key's small samples.
    def run(c):
        top = max(c) if c else 0
        best = cur = 0
        for v in c:
            cur = cur + 1 if top > 0 and v >= 0.2 * top else 0
            best = max(best, cur)
        return best
    print('%.3f %.3f' % (run(colx) / float(w), run(coly) / float(h)))
    sys.exit(0)
w, h, bpp, rows = read_png(args[0])
x0, x1, y0, y1 = int(0.25 * w), int(0.90 * w), int(0.15 * h), int(0.80 * h)
ink = 0
for y in range(y0, y1):
    r = rows[y]
    for x in range(x0, x1):
        px = r[x * bpp:x * bpp + min(bpp, 3)]
        if min(px) < 150 if bpp >= 3 else px[0] < 150:
            ink += 1
print('%.5f' % (ink / float((x1 - x0) * (y1 - y0))))

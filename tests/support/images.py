"""The PNG reader and picture comparison of the suite's Python checks (tests/web/check_web.py, tests/host/check_host.py):
the standard library alone (zlib, struct), no imaging package to install."""
import struct
import zlib


def read_png(path):
    """(width, height, RGB rows) of an 8-bit, non-interlaced RGB or RGBA PNG (what sdfc render and
    Chromium write)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, width, height, colour = 8, b"", 0, 0, 0
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, chunk = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunk[:13])
            assert depth == 8 and colour in (2, 6) and interlace == 0, f"{path}: unsupported PNG"
        elif kind == b"IDAT":
            idat += chunk
    raw, bpp = zlib.decompress(idat), 3 if colour == 2 else 4
    stride, rows, prev, i = width * bpp, [], bytearray(width * bpp), 0
    for _ in range(height):
        kind, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b, c = prev[x], prev[x - bpp] if x >= bpp else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(v for x in range(width) for v in line[x * bpp:x * bpp + 3]))
        prev = line
    return width, height, rows


def far_off_fraction(a, b):
    """The share of pixels more than 16 levels apart in some channel (1 where the sizes differ): the
    suite's rule for two pictures of one scene (at most 2%, or 0.5% for the C host)."""
    (wa, ha, ra), (wb, hb, rb) = a, b
    if (wa, ha) != (wb, hb):
        return 1.0
    far = 0
    for y in range(ha):
        row_a, row_b = ra[y], rb[y]
        for x in range(wa):
            if max(abs(row_a[3 * x + c] - row_b[3 * x + c]) for c in range(3)) > 16:
                far += 1
    return far / (wa * ha)

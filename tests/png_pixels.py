"""png_pixels.py: 8-bit RGB(A) PNGs as rows of bytes, for the tests' own checks (no imaging
library: what the tests decode is written by meshlit, 8-bit, non-interlaced)."""
import struct
import zlib


def rows(path):
    """(width, height, bytes per pixel, rows top first) of an 8-bit RGB or RGBA PNG."""
    data = open(path, 'rb').read()
    assert data[:8] == b'\x89PNG\r\n\x1a\n', path + ': not a PNG'
    i, idat = 8, b''
    while i < len(data):
        n = struct.unpack('>I', data[i:i + 4])[0]
        kind, chunk = data[i + 4:i + 8], data[i + 8:i + 8 + n]
        i += 12 + n
        if kind == b'IHDR':
            w, h, depth, colour = struct.unpack('>IIBB', chunk[:10])
        elif kind == b'IDAT':
            idat += chunk
    assert depth == 8 and colour in (2, 6), path + ': expected 8-bit RGB or RGBA'
    bpp = 3 if colour == 2 else 4
    raw, stride, prev, k, out = zlib.decompress(idat), w * bpp, bytearray(w * bpp), 0, []
    for _ in range(h):  # PNG's row filters undone
        f, line = raw[k], bytearray(raw[k + 1:k + 1 + stride])
        k += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + ((a + b) >> 1)) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out.append(line)
        prev = line
    return w, h, bpp, out


def pixel(path, x, y):
    """The RGB of pixel (x, y), y from the top."""
    w, h, bpp, r = rows(path)
    return tuple(r[y][x * bpp:x * bpp + 3])


def centre_pixel(path):
    w, h, _, _ = rows(path)
    return pixel(path, w // 2, h // 2)

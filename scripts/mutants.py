#!/usr/bin/env python3
"""Writes COUNT byte-mutants of a file, reproducibly: mutants.py SEED COUNT IN OUTDIR.

Each mutant applies 1 to 4 edits chosen by a PRNG seeded with SEED and the mutant's number:
flip bits of a byte, set a byte to 0x00, 0xff or a digit, insert or delete a run of bytes,
copy a 4-byte word over another (counts and offsets in binary formats), truncate, or repeat a
run. Mutant k is OUTDIR/mutant-K.EXT with IN's extension, so that the format is the same.
Standard library only; the same SEED gives the same files on every machine.
"""

import os
import random
import sys


def mutate(data, rng):
    b = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        if not b:
            b = bytearray(b"\0")
        i = rng.randrange(len(b))
        kind = rng.randrange(8)
        if kind == 0:
            b[i] ^= 1 << rng.randrange(8)
        elif kind == 1:
            b[i] = rng.choice([0x00, 0xFF, 0x7F, 0x80, ord("9"), ord("-"), ord(" "), ord("\n")])
        elif kind == 2:
            run = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
            b[i:i] = run
        elif kind == 3:
            del b[i:i + rng.randint(1, 16)]
        elif kind == 4 and len(b) >= 8:
            j = rng.randrange(len(b) - 3)
            k = rng.randrange(len(b) - 3)
            b[k:k + 4] = b[j:j + 4]
        elif kind == 5:
            del b[rng.randrange(len(b) + 1):]
        elif kind == 6:
            j = rng.randrange(len(b))
            b[i:i] = b[j:j + rng.randint(1, 64)]
        else:
            word = rng.choice([b"\xff\xff\xff\x7f", b"\0\0\0\x80", b"\xff\xff\xff\xff", b"\0\0\0\0"])
            b[i:i + 4] = word
    return bytes(b)


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__.strip().splitlines()[0])
    seed, count, src, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
    data = open(src, "rb").read()
    ext = os.path.splitext(src)[1]
    os.makedirs(out, exist_ok=True)
    for k in range(count):
        rng = random.Random("%d/%d" % (seed, k))
        with open(os.path.join(out, "mutant-%04d%s" % (k, ext)), "wb") as f:
            f.write(mutate(data, rng))


if __name__ == "__main__":
    main()

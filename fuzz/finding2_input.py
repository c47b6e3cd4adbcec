#!/usr/bin/env python3
"""Writes data/fuzz/fuzz_triangulation_updates/finding2_collinear_triple_hull_cluster: the
bytes that fuzz/fuzz_triangulation_updates.cpp decodes into finding 2's scene (docs/fuzzing.md,
tests/kinetic/finding2_test.cpp), bit for bit. The finding's reproducer bytes were not kept and
the decoder changed since (n <= 24, one read per statement), so the input is rebuilt from the
decoded values: unit 2^-19, velocity scale 2^-16, every disc shifted by 190 units (ceil of the
largest radius, disc 3's). Check: KINETRI_FUZZ_VERBOSE=1 on the file prints the test's discs."""
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

def u16(v): return [v & 255, (v >> 8) & 255]
def u32(v): return [(v >> s) & 255 for s in (0, 8, 16, 24)]
def i8(v): return v & 255

def scene():
    # header: n - 3 (mod 22), unit exponent (2^(b - 20 - 12) = 2^-19), r_grid, r_ring (unused
    # here), velocity scale 2^-19 * 2^10 / 128 = 2^-16
    b = [7 - 3, 13, 0, 0, 10]
    discs = [
        # kind 0 at (3000, 3000), radius 101 * 2^-1 * 3 = 151.5 units
        ([0] + u16(3000) + u16(3000) + [100, 1, 2], (-20, -13)),
        # kind 5: touching disc 0 (k = 31 + 2, direction (-3, -4)), x nudged -1 ulp: r = 13.5
        ([5, 0, 2, 6, 3], (28, 0)),
        # kind 0 at (2448, 2048), radius 8 units: on y = x - 400 (x - 800 in 2^-20 of the docs)
        ([0] + u16(2448) + u16(2048) + [7, 0, 0], (-46, -46)),
        # kind 7 near disc 0: offsets 255/256 - 1/2 and 1/2 - 2^-32 of 4 r0, radius r0 (1.25 - 2^-16)
        ([7, 0] + u32(0xFF000000) + u32(0xFFFFFFFF) + u16(0xFFFF), (-1, -1)),
        # kind 7 near disc 2, then near disc 4: equal offsets in x and y keep them on 2's line
        ([7, 2] + u32(0xFFFFFFFF) + u32(0xFFFFFFFF) + u16(0xFFFF), (-1, -1)),
        ([7, 4] + u32(0xFFFFFFFF) + u32(0xFFFFFFFF) + u16(0xFFFF), (-1, -1)),
        # kind 7 near disc 0: offsets -1/2 of 4 r0, radius r0 / 4
        ([7, 0] + u32(0) + u32(0) + u16(0), (0, 0)),
    ]
    for payload, (vx, vy) in discs:
        b += payload + [i8(vx), i8(vy)]
    # box with a 64-unit margin on both sides, no gravity, e = 1; what = 3 (byte-chosen order
    # and subset checks, then the engine), the shuffle bytes, the subset mask
    b += [0, 0, 3] + [0] * 6 + [1, 1, 0, 1, 0, 1, 1]
    return b

# Kinetic operations: 16 single steps (each event checked; the cluster at t = 1.38067 lies
# within them, see the test), the most the decoder reads.
OPS = [0, 0] * 16

if __name__ == '__main__':
    d = os.path.join(ROOT, 'data', 'fuzz', 'fuzz_triangulation_updates')
    with open(os.path.join(d, 'finding2_collinear_triple_hull_cluster'), 'wb') as f:
        f.write(bytes(scene() + OPS))

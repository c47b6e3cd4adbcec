#!/usr/bin/env python3
"""Writes the extreme-case scenes of data/extremes whose discs are listed one by one
(the others use the scene format's generators and are written by hand). Deterministic:
run it again and the files come out byte-identical. Usage: python3 make_extremes.py"""
import json, math, random, struct


def nextafter(x, k):
    """x moved by k units in the last place (k may be negative)."""
    bits = struct.unpack('<q', struct.pack('<d', x))[0]
    return struct.unpack('<d', struct.pack('<q', bits + k))[0]


def write(name, scene):
    with open(name, 'w') as f:
        json.dump(scene, f, indent=1)
        f.write('\n')


# The seed's grid start with every coordinate moved by -2..2 ulps: each square of four
# discs is co-circular up to the last bits, the classroom examples of the power test.
rng = random.Random(20240501)
discs = []
for row in range(12):
    for col in range(12):
        x = 0.15625 + 0.0625 * col
        y = 0.15625 + 0.0625 * row
        discs.append({'x': nextafter(x, rng.randint(-2, 2)), 'y': nextafter(y, rng.randint(-2, 2)), 'r': 0.02,
                      'density': 2600})
discs.append({'x': 0.0625, 'y': 0.5, 'r': 0.03, 'density': 2600, 'v': [1.0, 0.013], 'colour': 'red'})
write('perturbed-grid.json', {
    'kinetri_scene': 1, 'name': 'perturbed-grid',
    'description': '12 x 12 grid (spacing 1/16 m) with every coordinate moved by -2..2 ulps, and a striker: '
                   'co-circular squares up to the last bits (make_extremes.py)',
    'box': {'width': 1.0, 'height': 1.0}, 'discs': discs})

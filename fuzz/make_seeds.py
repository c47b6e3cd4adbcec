#!/usr/bin/env python3
"""Writes the structured seed inputs of data/fuzz/<target>/ (grids, rings, touching and
near-touching pairs, collinear runs, duplicates, extreme scales), following the byte
layouts decoded by fuzz/<target>.cpp. Deterministic; rerun after changing a decoder.
fuzz_scene's seeds are the shipped scenes (data/scenes, data/bad), copied by this script."""
import os, random, shutil, struct, glob

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

def write(target, name, data):
    d = os.path.join(ROOT, 'data', 'fuzz', target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), 'wb') as f:
        f.write(bytes(data))

def u16(v): return [v & 255, (v >> 8) & 255]
def i8(v): return v & 255

# --- fuzz_triangulation_updates: header n, unit exponent, r_grid, r_ring, vscale ---
def tri(n, unit_exp, r_grid, r_ring, vs, discs, box=0, phys=0, what=3, ops=()):
    b = [(n - 3) % 22, unit_exp + 20, r_grid - 1, r_ring - 1, vs]
    for kind, payload, (vx, vy) in discs:
        b += [kind] + payload + [i8(vx), i8(vy)]
    return b + [box, phys, what] + list(ops)

OPS = [0, 0, 1, 3, 2, 1, 0, 0, 1, 0, 2, 4, 0, 0, 1, 7, 2, 0, 0, 0]
rnd = random.Random(7)
def vel(): return (rnd.randint(-100, 100), rnd.randint(-100, 100))

grid = [(1, [i, j], vel()) for i in range(4) for j in range(4)]
write('fuzz_triangulation_updates', 'grid4x4_touching', tri(16, 0, 64, 8, 6, grid, ops=OPS))
write('fuzz_triangulation_updates', 'grid4x4_gaps', tri(16, -20, 40, 8, 6, grid, box=3, ops=OPS))
ring = [(2, [k % 6, k // 6], vel()) for k in range(24)]
write('fuzz_triangulation_updates', 'ring24', tri(24, 5, 8, 20, 8, ring, ops=OPS))
write('fuzz_triangulation_updates', 'ring_and_centre', tri(13, 20, 8, 30, 8, [(1, [8, 8], (0, 0))] + ring[:12], ops=OPS))
chain = [(0, u16(4000) + u16(4000) + [200, 0, 1], vel())] + [(4, [k, k % 12, k % 3], vel()) for k in range(11)]
write('fuzz_triangulation_updates', 'touching_chain', tri(12, 0, 8, 8, 8, chain, phys=1, ops=OPS))
near = [(0, u16(3000) + u16(3000) + [100, 1, 2], vel())] + [(5, [k % 3, k % 12, k % 5, 4 + k % 9], vel()) for k in range(9)]
write('fuzz_triangulation_updates', 'near_touching', tri(10, -7, 8, 8, 10, near, ops=OPS))
col = [(0, u16(1000) + u16(1000) + [10, 0, 1], vel()), (0, u16(1300) + u16(1400) + [10, 0, 1], vel())] + \
      [(6, [0, 1, k], vel()) for k in range(6)]
write('fuzz_triangulation_updates', 'collinear', tri(8, 3, 8, 8, 4, col, ops=OPS))
dup = [(0, u16(500 * k) + u16(700 * k % 8192) + [50 + k, 0, 2], vel()) for k in range(1, 6)] + \
      [(3, [k, 10 * k, 0, 3], vel()) for k in range(5)]
write('fuzz_triangulation_updates', 'duplicates', tri(10, 0, 8, 8, 4, dup, what=7))
ratio = [(0, u16(4096) + u16(4096) + [255, 0, 15], vel())] + \
        [(0, u16(rnd.randrange(8192)) + u16(rnd.randrange(8192)) + [1, 4, 0], vel()) for _ in range(20)]
write('fuzz_triangulation_updates', 'radius_ratio_4000', tri(21, 10, 8, 8, 12, ratio, phys=2, ops=OPS))
fine = [(0, u16(2000) + u16(2000) + [60, 0, 3], vel())] + [(7, [0] + [rnd.randrange(256) for _ in range(10)], vel()) for _ in range(7)]
write('fuzz_triangulation_updates', 'full_precision_cluster', tri(8, -3, 8, 8, 9, fine, ops=OPS))
write('fuzz_triangulation_updates', 'small3', tri(3, 0, 8, 8, 8, [(0, u16(100) + u16(100) + [50, 0, 1], (50, 0)),
      (0, u16(600) + u16(120) + [50, 0, 1], (-50, 3)), (0, u16(300) + u16(700) + [50, 0, 1], (0, -40))], ops=OPS))
for k in range(6):
    write('fuzz_triangulation_updates', f'random{k}', [rnd.randrange(256) for _ in range(60 + 40 * k)])

# --- fuzz_predicates: mode byte then the family's bytes ---
def f64(x): return list(struct.pack('<d', x))
write('fuzz_predicates', 'raw_unit', [0] + sum((f64(rnd.random()) for _ in range(12)), []))
write('fuzz_predicates', 'raw_subnormal', [0] + sum((f64(rnd.random() * 2.0**-1060) for _ in range(12)), []))
write('fuzz_predicates', 'raw_huge', [0] + sum((f64(rnd.random() * 1e300) for _ in range(12)), []))
write('fuzz_predicates', 'ints_tie', [1] + u16(1074) + [2, 0, 3, 0, 0, 2, 0, 1, 2, 2, 1, 1, 1, 1, 1])
write('fuzz_predicates', 'ints_tiny', [1] + u16(0) + [rnd.randrange(256) for _ in range(12)])
for k, (e, nudge) in enumerate([(993, 3), (1000 - 7, 0), (100, 4), (1900, 6)]):
    write('fuzz_predicates', f'cocircular{k}', [2] + u16(e) + [5, 10, 7, 20, k % 4, 0, 0, 3, 1, 5, 2, 9, 3, 1, nudge])
write('fuzz_predicates', 'shared_base', [3] + f64(0.1) + u16(1074 - 52) + [rnd.randrange(256) for _ in range(24)])
write('fuzz_predicates', 'copies', [3] + f64(12345.678) + u16(1000) + [40, 1, 0, 3, 1, 2, 50, 7, 1, 1, 2, 3, 5, 8, 13, 21])

# --- fuzz_roots: mode byte then the family's bytes ---
write('fuzz_roots', 'int_products', [0, 4, 1, 2, 3, 1, 3, 2, 5, 1, 1, 3])
write('fuzz_roots', 'int_touch', [0, 4, 5, 4, 5, 4, 3, 1, 7, 6, 0])
write('fuzz_roots', 'raw_quartic', [1, 4] + sum((f64(c) for c in (24.0, -50.0, 35.0, -10.0, 1.0)), []))
write('fuzz_roots', 'raw_scaled', [1, 4] + sum((f64(c * 1e200) for c in (24.0, -50.0, 35.0, -10.0, 1.0)), []))
write('fuzz_roots', 'raw_triple', [1, 4] + sum((f64(c) for c in (4.0, -13.0, 15.0, -7.0, 1.0)), []))
write('fuzz_roots', 'motion_cocircular', [2, 40, 8, 1, 2] + [rnd.randrange(256) for _ in range(12)])
write('fuzz_roots', 'motion_generic', [2, 45, 10, 0] + [rnd.randrange(256) for _ in range(30)])
write('fuzz_roots', 'separated', [3, 30, 3, 0] + u16(100) + u16(400) + u16(800) + u16(12345) + [20, 0, 0, 1] + u16(1050))
write('fuzz_roots', 'separated_pair', [3, 45, 3, 1] + u16(10) + u16(3000) + [0, 1] + u16(500) + u16(700) + [1] + u16(300))
write('fuzz_roots', 'collision', [4, 60, 60] + [rnd.randrange(256) for _ in range(16)])
write('fuzz_roots', 'collision_tiny', [4, 0, 120] + [rnd.randrange(256) for _ in range(16)])
write('fuzz_roots', 'near_ties', [5] + u16(500) + [rnd.randrange(256) for _ in range(10)])

# --- fuzz_scene: the shipped scenes, good and bad ---
d = os.path.join(ROOT, 'data', 'fuzz', 'fuzz_scene')
os.makedirs(d, exist_ok=True)
for f in sorted(glob.glob(os.path.join(ROOT, 'data', 'scenes', '*.json')) + glob.glob(os.path.join(ROOT, 'data', 'bad', '*.json'))):
    shutil.copy(f, os.path.join(d, os.path.basename(os.path.dirname(f)) + '_' + os.path.basename(f)))

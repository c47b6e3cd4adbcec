#!/usr/bin/env python3
"""Deterministic random byte mutations of fuzz_triangulation_updates inputs, run through the
target's body in the gcc build (fuzz/replay_main.cpp), for rechecks without clang or
libFuzzer (docs/fuzzing.md, findings 12 and 13).

  fuzz/mutate_replay.py --build BUILD --count N --seed S --out DIR [--bases GLOB ...]

BUILD is a configured build directory whose kinetri_core / kinetri_verify objects the body
needs are built (the script says which are missing); the driver is compiled from BUILD's
source tree (this script's replay_main.cpp, the body and the engine of BUILD's tree) into
DIR/replay once, so an older checkout's build can be rechecked with the same mutants. Mutant k is a copy of a base (chosen by the generator
seeded with S) with 1 to 4 edits: a byte set to a random value, a bit flipped, a random
byte inserted or a byte deleted. The same (S, N, bases) give the same mutants everywhere.
--reuse runs the mutants already in DIR (e.g. written for another build). Prints
one line per failure and a summary; DIR/results.tsv holds every result (mutant, base,
ok / FAIL / CRASH / HANG, message)."""
import argparse, glob, os, random, re, select, subprocess, sys, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))  # the driver's source; the body's is BUILD's tree

OBJECTS = ['src/kinetri/kinetic/engine_double', 'src/kinetri/kinetic/engine_mpfr', 'src/kinetri/kinetic/certified',
           'src/kinetri/kinetic/exact_geometry', 'src/kinetri/triangulation/tds',
           'src/kinetri/triangulation/regular_triangulation', 'src/kinetri/triangulation/periodic',
           'src/kinetri/geometry/filtered_predicates', 'src/kinetri/scene/exact_checks',
           'src/kinetri/number/number_traits', 'src/kinetri/number/types', 'src/kinetri/polynomial/roots',
           'src/kinetri/polynomial/sturm', 'src/kinetri/polynomial/certified_roots', 'src/kinetri/physics/wall_roots']
VERIFY_OBJECTS = ['verify/cgal_oracle', 'verify/exact_roots', 'verify/dyadic']


def source_dir(build):
    for line in open(os.path.join(build, 'CMakeCache.txt')):
        if line.startswith('CMAKE_HOME_DIRECTORY:'):
            return line.split('=', 1)[1].strip()
    sys.exit(f'{build}: no CMAKE_HOME_DIRECTORY in CMakeCache.txt')


def compile_driver(build, out):
    exe = os.path.join(out, 'replay')
    if os.path.exists(exe):
        return exe
    src = source_dir(build)
    objs = [os.path.join(build, 'CMakeFiles/kinetri_core.dir', o + '.cpp.o') for o in OBJECTS] + \
           [os.path.join(build, 'CMakeFiles/kinetri_verify.dir', o + '.cpp.o') for o in VERIFY_OBJECTS]
    missing = [o for o in objs if not os.path.exists(o)]
    if missing:
        sys.exit('not built: ' + ' '.join(missing))
    cmd = ['g++', '-std=gnu++20', '-O2', '-DNDEBUG', '-frounding-math', '-DBOOST_ALL_NO_LIB', '-DCGAL_USE_GMPXX=1',
           '-DCGAL_USE_MPFI', '-I' + src, '-I' + os.path.join(src, 'src'), '-isystem', '/usr/include/eigen3',
           os.path.join(HERE, 'replay_main.cpp'), *objs, '-lmpfi', '-lmpfr', '-lgmpxx', '-lgmp', '-lquadmath',
           '-o', exe]
    subprocess.run(cmd, check=True)
    return exe


def mutate(rnd, data):
    b = bytearray(data)
    for _ in range(rnd.randint(1, 4)):
        op = rnd.randrange(4)
        if op == 0 and b:
            b[rnd.randrange(len(b))] = rnd.randrange(256)
        elif op == 1 and b:
            b[rnd.randrange(len(b))] ^= 1 << rnd.randrange(8)
        elif op == 2:
            b.insert(rnd.randrange(len(b) + 1), rnd.randrange(256))
        elif b:
            del b[rnd.randrange(len(b))]
    return bytes(b)


def run_all(exe, paths, timeout):
    """Results per path: ('ok' | 'FAIL' | 'CRASH' | 'HANG', message)."""
    results, todo = {}, list(paths)
    while todo:
        # The paths through a file: writing them to a pipe while the driver fills its stdout
        # pipe would deadlock.
        with tempfile.TemporaryFile('w+') as paths_file:
            paths_file.write(''.join(x + '\n' for x in todo))
            paths_file.seek(0)
            p = subprocess.Popen([exe], stdin=paths_file, stdout=subprocess.PIPE, text=True, bufsize=1)
        current = None
        while True:
            ready, _, _ = select.select([p.stdout], [], [], timeout)
            if not ready:  # the input being run hangs
                p.kill()
                p.wait()
                results[current] = ('HANG', f'no result within {timeout} s')
                break
            line = p.stdout.readline()
            if not line:
                rc = p.wait()
                if current is not None and current not in results:
                    results[current] = ('CRASH', f'exit status {rc}')
                break
            line = line.rstrip('\n')
            if line.startswith('run '):
                current = line[4:]
            elif line.startswith('ok '):
                results[line[3:]] = ('ok', '')
            elif line.startswith('FAIL '):
                path, _, msg = line[5:].partition('\t')
                results[path] = ('FAIL', msg)
        todo = [x for x in todo if x not in results]
    return results


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--build', required=True)
    ap.add_argument('--out', required=True)
    ap.add_argument('--count', type=int, default=1000)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--bases', nargs='+', default=None, help='globs of base inputs (default: the grid seeds and '
                    'finding13_* of BUILD\'s source tree)')
    ap.add_argument('--reuse', action='store_true', help='run the mutants already in OUT/mutants')
    ap.add_argument('--timeout', type=float, default=120)
    a = ap.parse_args()
    os.makedirs(os.path.join(a.out, 'mutants'), exist_ok=True)
    exe = compile_driver(a.build, a.out)
    mdir = os.path.join(a.out, 'mutants')
    if a.reuse:
        names = sorted(os.listdir(mdir))
        base_of = {n: open(os.path.join(mdir, n + '.base')).read() if os.path.exists(os.path.join(mdir, n + '.base'))
                   else '?' for n in names if not n.endswith('.base')}
    else:
        corpus = os.path.join(source_dir(a.build), 'data', 'fuzz', 'fuzz_triangulation_updates')
        globs = a.bases or [os.path.join(corpus, 'grid*'), os.path.join(corpus, 'finding13_*')]
        bases = sorted({f for g in globs for f in glob.glob(g)})
        if not bases:
            sys.exit('no base inputs')
        data = {f: open(f, 'rb').read() for f in bases}
        rnd = random.Random(a.seed)
        base_of = {}
        for k in range(a.count):
            base = rnd.choice(bases)
            name = f'm{k:06d}'
            with open(os.path.join(mdir, name), 'wb') as f:
                f.write(mutate(rnd, data[base]))
            with open(os.path.join(mdir, name + '.base'), 'w') as f:
                f.write(os.path.basename(base))
            base_of[name] = os.path.basename(base)
    names = sorted(base_of)
    start = time.time()
    results = run_all(exe, [os.path.join(mdir, n) for n in names], a.timeout)
    counts = {}
    with open(os.path.join(a.out, 'results.tsv'), 'w') as f:
        for n in names:
            status, msg = results[os.path.join(mdir, n)]
            counts[status] = counts.get(status, 0) + 1
            f.write(f'{n}\t{base_of[n]}\t{status}\t{msg}\n')
            if status != 'ok':
                # the message without the disc list (long) and the source path's directory
                short = re.sub(r': \[\(.*$', '', msg)
                print(f'{status} {n} ({base_of[n]}): {short[:300]}')
    print(f'{len(names)} mutants in {time.time() - start:.0f} s: ' +
          ', '.join(f'{k} {v}' for k, v in sorted(counts.items())))


if __name__ == '__main__':
    main()

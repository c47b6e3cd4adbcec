#!/usr/bin/env bash
# usage: tests/bench/cgq.sh BINARY SCENE [extra run args]
# Instructions an event of `BINARY run SCENE`, counted by callgrind over events 2,000..20,000
# (the run to 20,000 events minus the run to 2,000, over 18,000): set-up and the start cancel.
# valgrind hides AVX-512, so this counts the AVX2 path where both exist.
B=$1; S=$2; shift 2; EXTRA=("$@"); D=$(mktemp -d)
ir() { valgrind --tool=callgrind --callgrind-out-file=$D/cg.$1 "$B" run "$S" --max-events $1 --quiet --out $D/o "${EXTRA[@]}" >/dev/null 2>$D/err.$1; grep -E '^(summary|totals):' $D/cg.$1 | head -1 | awk '{print $2}'; }
a=$(ir 20000); b=$(ir 2000)
python3 -c "print(f'{($a-$b)/18000:.1f} instr/event  ({$a} - {$b})')"
rm -rf $D

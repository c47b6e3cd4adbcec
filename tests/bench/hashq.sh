#!/usr/bin/env bash
# usage: tests/bench/hashq.sh [BINARY]  -- runs the eight pinned event hashes (README) and says ok/DIFF for each.
# A change meant to keep the event sequence bit for bit must leave all eight ok.
B=$(realpath "${1:-build/kinetri}"); cd "$(dirname "$0")/../.." || exit 2
D=$(mktemp -d)
chk() { local want=$1; shift; "$B" run "$@" --quiet --out $D/o >/dev/null 2>&1; local got=$(python3 -c "import json;print(json.load(open('$D/o/summary.json'))['event_hash'])" 2>/dev/null); if [ "$got" = "$want" ]; then echo "ok   $got $*"; else echo "DIFF got=$got want=$want $*"; fi; }
chk f1f73f2a4f127e0b data/scenes/gas-1024.json --max-events 60000
chk 5e0448c7147ceaf7 data/scenes/gas-1024.json --max-events 2000000
chk cbb4a4fccc9c5dd7 data/scenes/periodic-gas-1024.json --max-events 60000
chk 94cb2e328da350fa data/scenes/periodic-x-channel.json --max-events 60000
chk b223dbe9152cf9ad data/scenes/default.json --until 5
chk 63aaf66ef3e09811 data/scenes/gas-1024.json --number certified --max-events 60000
chk bcf02e4340b38a5a data/scenes/seed-shear.json --number certified --max-events 10000
chk a07490b553253799 data/scenes/seed-vertical.json --number certified --max-events 20000
rm -rf $D

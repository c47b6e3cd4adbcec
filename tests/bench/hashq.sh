#!/usr/bin/env bash
# usage: tests/bench/hashq.sh [BINARY]  -- runs the eight pinned event hashes (README) and says ok/DIFF for each.
# A change meant to keep the event sequence bit for bit must leave all eight ok.
B=$(realpath "${1:-build/kinetri}"); cd "$(dirname "$0")/../.." || exit 2
D=$(mktemp -d)
chk() { local want=$1; shift; "$B" run "$@" --quiet --out $D/o >/dev/null 2>&1; local got=$(python3 -c "import json;print(json.load(open('$D/o/summary.json'))['event_hash'])" 2>/dev/null); if [ "$got" = "$want" ]; then echo "ok   $got $*"; else echo "DIFF got=$got want=$want $*"; fi; }
chk 24538b7b9941d270 data/scenes/gas-1024.json --max-events 60000
chk e2997d0284469dd2 data/scenes/gas-1024.json --max-events 2000000
chk cc812d95c2568fba data/scenes/periodic-gas-1024.json --max-events 60000
chk c9a7da0234b54022 data/scenes/periodic-x-channel.json --max-events 60000
chk 91aca2e41f81b0aa data/scenes/default.json --until 5
chk 73babe22a04f351b data/scenes/gas-1024.json --number certified --max-events 60000
chk a203f05d839b0785 data/scenes/seed-shear.json --number certified --max-events 10000
chk f67f71ef2e254110 data/scenes/seed-vertical.json --number certified --max-events 20000
rm -rf $D

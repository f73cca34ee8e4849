#!/bin/sh
# Start-up of the 10^7-spring density scene (tests/benchmarks/density-1e7.toml), whole process:
# time to the first frame (`animate --frames 1:1`, PNG frames) and the whole still `render`
# (60 steps, the last state binned), 3 runs each with /usr/bin/time -v (wall, user, system,
# peak RSS), the load before and after. With two binaries, they alternate run by run (a
# before / after comparison under the same load).
#   tests/benchmarks/density_startup.sh [build/release/bin/phasespace [OTHER/phasespace]]
set -eu
bins=${*:-build/release/bin/phasespace}
scene=$(dirname "$0")/density-1e7.toml
work=$(mktemp -d /tmp/density-startup.XXXXXX)
trap 'rm -rf "$work"' EXIT
sed '/^\[animation\]/,$d' "$scene" > "$work/still.toml"
field() { sed -n "s/^[[:space:]]*$1: //p" "$work/time"; }
report() {
    echo "$1 $2: wall $(field 'Elapsed (wall clock) time (h:mm:ss or m:ss)'), user $(field 'User time (seconds)') s, system $(field 'System time (seconds)') s, peak RSS $(( $(field 'Maximum resident set size (kbytes)') / 1024 )) MiB"
}
uptime
for run in 1 2 3; do
    for bin in $bins; do
        rm -rf "$work/frames"
        /usr/bin/time -v -o "$work/time" "$bin" animate "$scene" -q --format frames \
            --frames 1:1 -o "$work/frames" > /dev/null
        report "run $run: $bin" "animate, first frame"
        /usr/bin/time -v -o "$work/time" "$bin" render "$work/still.toml" \
            -o "$work/still.png" > /dev/null 2>&1
        report "run $run: $bin" "render"
    done
done
uptime

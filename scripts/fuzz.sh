#!/usr/bin/env bash
# Fuzzing: builds the `fuzz` preset (clang-14, libFuzzer, ASan + UBSan) and runs each libFuzzer
# target of tests/fuzz for a bounded time, all at once (about SECONDS of wall time in total).
#   scripts/fuzz.sh [SECONDS] [--werror]   seconds per target, default 60
#   FUZZ_TARGETS="scene png" scripts/fuzz.sh 600
# Exits 1 when the build fails or a target finds a crash, undefined behaviour, a leak, an out-of-memory or a
# timeout (> 10 s for one input); the input is kept in build/fuzz/crashes/ and its path printed.
# The corpus each target grows is kept in build/fuzz/corpus/TARGET for the next run; the seeds
# (assets/scenes, everything under tests/data, generated PNGs) are rebuilt every run. Exit 2 for
# bad usage. --werror: warnings are errors, as in CI.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=60
werror=OFF
for arg in "$@"; do
  case "$arg" in
    --werror) werror=ON ;;
    *[!0-9]* | 0*)
      echo "usage: scripts/fuzz.sh [SECONDS] [--werror] (SECONDS: a positive whole number," \
        "got '$arg')" >&2
      exit 2 ;;
    *) seconds=$arg ;;
  esac
done
targets=${FUZZ_TARGETS:-scene set png manifest command request expression}
for t in $targets; do
  case "$t" in
    scene|set|png|manifest|command|request|expression) ;;
    *) echo "fuzz: unknown target '$t' in FUZZ_TARGETS (known: scene set png manifest command request expression)" >&2; exit 2 ;;
  esac
done
bash "$root/scripts/setup.sh"  # clang-14 and libclang-rt-14-dev among the packages
cd "$root"

work=build/fuzz
mkdir -p "$work"
log="$work/build.log"
started=$(date +%s)
if ! { cmake --preset fuzz -DPHASESPACE_WERROR="$werror" && cmake --build --preset fuzz -j"${FUZZ_BUILD_JOBS:-2}"; } >"$log" 2>&1; then
  tail -n 40 "$log" >&2
  echo "fuzz: the fuzz preset does not build (log: $log)" >&2
  exit 1
fi
echo "fuzz: built the fuzz preset in $(($(date +%s) - started)) s"

# Seeds: scene texts, --set lines derived from them ("table.key=value", panel[i].key=value),
# PNGs; each target also gets its own regression inputs.
seeds="$work/seeds"
rm -rf "$seeds"
mkdir -p "$seeds/scene" "$seeds/set" "$seeds/png" "$seeds/manifest" "$seeds/command" "$seeds/request" \
  "$seeds/expression"
regressions=tests/data/fuzz-regressions
mapfile -t scenes < <(find assets/scenes tests/data -type f -name '*.toml' -not -path "$regressions/*" | sort)
i=0
for f in "${scenes[@]}"; do
  i=$((i + 1))
  cp "$f" "$seeds/scene/$i-$(basename "$f")"
  awk '
    /^[ \t]*\[\[[^]]*\]\]/ { t = $0; gsub(/[][ \t]/, "", t); n[t]++; table = t "[" (n[t] - 1) "]"; next }
    /^[ \t]*\[[^]]*\]/     { t = $0; gsub(/[][ \t]/, "", t); table = t; next }
    /^[ \t]*#/ || !/=/     { next }
    { eq = index($0, "="); key = substr($0, 1, eq - 1); gsub(/[ \t]/, "", key)
      print (table == "" ? "" : table ".") key "=" substr($0, eq + 1) }
  ' "$f" >"$seeds/set/$i-$(basename "$f" .toml).txt"
done
find tests/data -type f -name '*.png' -not -path "$regressions/*" -exec cp -t "$seeds/png" {} +
python3 tests/fuzz/make_png_seeds.py "$seeds/png"
# manifests: the golden manifest and every .toml under tests/data (most are refused early);
# commands: the interactive docs' example lines and JSON requests, and the session tests' scripts
find tests/golden tests/data -type f -name '*.toml' -not -path "$regressions/*" -exec cp -t "$seeds/manifest" {} +
find tests/data -type f \( -name '*.txt' -o -name '*.jsonl' \) -not -path "$regressions/*" -exec cp -t "$seeds/command" {} +
grep -hE '^\s*(set|step|run|render|animate|save|show|help|reset|quit|\{)' assets/docs/*.md >"$seeds/command/docs.txt" || true
# force expressions: every `force = "..."` of the scenes and docs, one a file
grep -hoE 'force = "[^"]*"' assets/scenes/*.toml assets/docs/*.md tests/data -r 2>/dev/null |
  sed -e 's/^force = "//' -e 's/"$//' | sort -u |
  awk -v d="$seeds/expression" '{ f = d "/" NR ".txt"; printf "%s", $0 > f; close(f) }' || true
for t in scene set png manifest command request expression; do
  if [ -d "$regressions/$t" ]; then cp -r "$regressions/$t/." "$seeds/$t/"; fi
done

crashes="$work/crashes"
mkdir -p "$crashes"
stamp="$work/run.stamp"
touch "$stamp"
declare -A pid dict=([scene]=tests/fuzz/scene.dict [set]=tests/fuzz/scene.dict [png]=tests/fuzz/png.dict
  [manifest]=tests/fuzz/scene.dict [command]=tests/fuzz/command.dict [request]=tests/fuzz/request.dict [expression]=tests/fuzz/expression.dict)
for t in $targets; do
  mkdir -p "$work/corpus/$t"
  "$work/bin/phasespace_${t}_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -dict="${dict[$t]}" -artifact_prefix="$crashes/$t-" -print_final_stats=1 \
    "$work/corpus/$t" "$seeds/$t" >"$work/$t.log" 2>&1 &
  pid[$t]=$!
done

failed=0
for t in $targets; do
  if wait "${pid[$t]}"; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$t.log")
    cov=$(grep -o 'cov: [0-9]*' "$work/$t.log" | tail -n 1)
    echo "fuzz: $t: ok, ${runs:-?} inputs in $seconds s, $cov, corpus $(find "$work/corpus/$t" -type f | wc -l) files"
  else
    failed=1
    echo "fuzz: $t: FAILED; the end of its log ($work/$t.log):" >&2
    grep -v '^#[0-9]' "$work/$t.log" | tail -n 60 >&2
    while IFS= read -r input; do
      echo "fuzz: $t: the failing input is kept at $input" >&2
      echo "fuzz: $t: reproduce with $work/bin/phasespace_${t}_fuzz $input" >&2
    done < <(find "$crashes" -type f -name "$t-*" -newer "$stamp")
  fi
done
exit "$failed"

#!/usr/bin/env bash
# Builds the libFuzzer targets (clang) and runs each for the given seconds (default 60), as many
# at once as there are cores, printing one line per fuzzer: runs, coverage, and whether it
# stayed crash-free.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
scripts/install-deps.sh --test
if [[ ! -d fuzz ]]; then echo "no fuzzers yet"; exit 0; fi
cmake --preset fuzz
# Only the fuzzers and the modules they link, not the whole tree.
targets=$(for f in fuzz/fuzz_*.cpp; do basename "$f" .cpp; done)
# shellcheck disable=SC2086
cmake --build --preset fuzz -j "$(nproc)" --target $targets

# Runs one fuzzer; its verdict goes to build/fuzz/<name>.verdict, its log to <name>.log.
run_fuzzer() {
  local fuzzer=$1 name corpus seeds log
  name=$(basename "$fuzzer")
  corpus="build/fuzz/corpus/$name"
  mkdir -p "$corpus"
  seeds="fuzz/seeds/${name#fuzz_}"
  log="build/fuzz/$name.log"
  # A fixed seed: a CI run repeats what passed here (libFuzzer picks one at random otherwise).
  if "$fuzzer" -seed=1 -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
      -artifact_prefix="build/fuzz/$name-" "$corpus" \
      $( [[ -d "$seeds" ]] && echo "$seeds" ) > "$log" 2>&1; then
    echo "$name: crash-free for ${seconds} s; $(grep -E '^#[0-9]+.*DONE' "$log" | tail -1)" \
      > "build/fuzz/$name.verdict"
  else
    echo "$name: FAILED (the input that broke it: build/fuzz/$name-crash-*)" \
      > "build/fuzz/$name.verdict"
  fi
}

fuzzers=()
for fuzzer in build/fuzz/fuzz/fuzz_*; do [[ -x "$fuzzer" ]] && fuzzers+=("$fuzzer"); done
rm -f build/fuzz/*.verdict
running=0
for fuzzer in "${fuzzers[@]}"; do
  if (( running >= $(nproc) )); then wait -n; running=$((running - 1)); fi
  run_fuzzer "$fuzzer" &
  running=$((running + 1))
done
wait

status=0
for fuzzer in "${fuzzers[@]}"; do
  name=$(basename "$fuzzer")
  cat "build/fuzz/$name.verdict"
  if grep -q FAILED "build/fuzz/$name.verdict"; then tail -40 "build/fuzz/$name.log"; status=1; fi
done
exit $status

#!/usr/bin/env bash
# Fuzzes the scene parser, the PNG decoding of `compare`, and `[test]` tables and SVG path
# data (test_and_path: first byte even = a case file, odd = path data) with cargo-fuzz:
#   scripts/fuzz.sh [RUNS]          RUNS inputs per target (default 100000)
#   FUZZ_TARGETS="scene" scripts/fuzz.sh 1000000
# Installs the nightly toolchain and cargo-fuzz if missing. The corpus is seeded from every
# example, golden scene and golden PNG; corpora and crash artifacts stay under fuzz/ (ignored
# by git). A crash stops the run with a non-zero exit and the input in fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-100000}"
targets="${FUZZ_TARGETS:-scene png test_and_path}"

if ! rustup toolchain list | grep -q '^nightly'; then
  rustup toolchain install nightly --profile minimal
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  cargo install cargo-fuzz --locked
fi

mkdir -p fuzz/corpus/scene fuzz/corpus/png fuzz/corpus/test_and_path
cp scenes/*.toml scenes/*/*.toml tests/golden/scenes/*.toml fuzz/corpus/scene/ 2>/dev/null || true
cp tests/golden/*.png fuzz/corpus/png/
# test_and_path: every golden case file behind a 0 byte, every scene's path data behind a 1.
for f in tests/golden/*.toml; do
  { printf '\0'; cat "$f"; } > "fuzz/corpus/test_and_path/case-$(basename "$f")"
done
n=0
grep -ho '^d = ".*"' scenes/*.toml tests/golden/*.toml 2>/dev/null | sed 's/^d = "//; s/"$//' |
  while IFS= read -r d; do
    n=$((n + 1))
    printf '\1%s' "$d" > "fuzz/corpus/test_and_path/path-$n"
  done
printf '\1%s' "M-65.4,9z" > fuzz/corpus/test_and_path/path-tiger-dot

for t in $targets; do
  echo "fuzz: $t, $runs runs"
  # -s none: the targets are safe Rust; without ASan a run is several times faster.
  cargo +nightly fuzz run -s none "$t" "fuzz/corpus/$t" -- \
    -runs="$runs" -max_len=65536 -timeout=10 -print_final_stats=1
done

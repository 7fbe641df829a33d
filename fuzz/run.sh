#!/usr/bin/env bash
# Runs one fuzz target with cargo-fuzz (libFuzzer) for a given time.
#
#   bash fuzz/run.sh world_file 600     # the world-file parser + validator, 10 minutes
#   bash fuzz/run.sh urdf 600           # the URDF vehicle loader, 10 minutes
#
# Needs cargo-fuzz (`cargo install cargo-fuzz`). cargo-fuzz asks for nightly features
# (-Zsanitizer=address); on the stable toolchain RUSTC_BOOTSTRAP=1 enables them.
# The corpus starts from the repository's own files (fuzz/corpus/<target>, not committed); crashes
# land in fuzz/artifacts/<target>/. Keep every crash input that was fixed in
# tests/data/fuzz/<target>/: tests/fuzz_regressions.rs replays them in CI.
set -euo pipefail
target=${1:?usage: fuzz/run.sh world_file|urdf SECONDS}
seconds=${2:-600}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
corpus="$here/corpus/$target"
mkdir -p "$corpus"
case "$target" in
  world_file)
    # The fuzzed file pretends to live in worlds/ (fuzz/harness.rs, fuzz_world_path).
    cp "$repo"/worlds/*.toml "$corpus"/
    for f in "$repo"/tests/data/bad/world/*.toml; do
      sed 's|\.\./\.\./\.\./\.\./models/|../models/|' "$f" > "$corpus/bad_$(basename "$f")"
    done
    dict="$here/world_file.dict"
    ;;
  urdf)
    cp "$repo"/models/*.urdf "$repo"/models/gym-pybullet-drones/*.urdf "$corpus"/
    for f in "$repo"/tests/data/bad/urdf/*.urdf; do cp "$f" "$corpus/bad_$(basename "$f")"; done
    dict="$here/urdf.dict"
    ;;
  *) echo "unknown target $target (world_file or urdf)" >&2; exit 2 ;;
esac
for f in "$repo"/tests/data/fuzz/"$target"/*; do
  [ -e "$f" ] && cp "$f" "$corpus"/
done
cd "$here"
RUSTC_BOOTSTRAP=1 cargo fuzz run "$target" "$corpus" -- \
  -dict="$dict" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -max_len=16384

#!/usr/bin/env bash
# The .text of the library `wip export` builds, per controller and precision,
# on the EKF, for Table I's robot, on the host target (x86-64 here; add
# --target thumbv7em-none-eabihf to the export for a Cortex-M4F once rustup
# has that target). As firmware-size/measure.sh counts: `size` of the
# archive's LTO'd member (every byte of Rust code the library's functions
# reach) and, apart, compiler_builtins' members (each linked only if called).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked --quiet -p wip-cli
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for controller in velocity lqr position parking cascade; do
  for precision in f64 f32; do
    ./target/release/wip export --controller "$controller" --estimator ekf \
      --precision "$precision" --out "$out/$controller-$precision" > /dev/null
    library="$out/$controller-$precision/libwip_firmware.a"
    own=$(size "$library" | awk '$6 ~ /^wip_firmware-/ {text += $1} END {print text}')
    builtins=$(size "$library" | awk '$6 ~ /^compiler_builtins-/ {text += $1} END {print text}')
    echo "$controller $precision: .text of the library's own code $own bytes; compiler_builtins' members $builtins bytes"
  done
done

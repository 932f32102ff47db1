#!/usr/bin/env bash
# The .text of the firmware-size static library in f64 and in f32, on the
# host target (x86-64 here; for a Cortex-M4F add --target thumbv7em-none-eabihf
# once that target is installed). `size` counts each member of the archive;
# the LTO'd member holds every byte of Rust code the two functions reach,
# compiler_builtins' members the runtime's helpers.
set -euo pipefail
cd "$(dirname "$0")"
for precision in f64 f32; do
  features=""
  if [ "$precision" = f32 ]; then features="--features single"; fi
  target_dir="target/$precision"
  cargo build --release --locked --quiet $features --target-dir "$target_dir"
  library="$target_dir/release/libfirmware_size.a"
  own=$(size "$library" | awk '$6 ~ /^firmware_size-/ {text += $1} END {print text}')
  builtins=$(size "$library" | awk '$6 ~ /^compiler_builtins-/ {text += $1} END {print text}')
  echo "$precision: .text of the Rust code the two functions reach (the LTO'd member) $own bytes; compiler_builtins' members (every helper, linked only if called) $builtins bytes"
done

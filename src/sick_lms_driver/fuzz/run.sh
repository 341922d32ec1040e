#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# Build the LMS 2xx fuzzers (libFuzzer + ASan + UBSan) and run them, one after
# the other (never two at once).
#   src/sick_lms_driver/fuzz/run.sh SECONDS [TARGET...]
#   src/sick_lms_driver/fuzz/run.sh SECONDS all      # every target, SECONDS each
# Targets: decoder (default; the telegram decoder and every reply decoder),
# emulator (the emulator's request parser and device state machine),
# assembler (the scan assembler). Extra libFuzzer flags may be given in
# LMS_FUZZ_FLAGS (e.g. LMS_FUZZ_FLAGS=-runs=100000000 with SECONDS 0 = no time limit).
# Build output goes to $LMS_FUZZ_BUILD_DIR (default: <repo>/build/fuzz). Seeds
# come from checked-in files: test/data/realdevice-corpus.hex (decoder) and
# fuzz/corpus/<target>.hex (one seed per line, hex). Exits non-zero if a
# fuzzer finds a crash, a leak, undefined behaviour or a broken invariant.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

seconds=${1:-60}
shift || true
targets=("$@")
[[ ${#targets[@]} -eq 0 ]] && targets=(decoder)
[[ ${targets[0]} == all ]] && targets=(decoder emulator assembler)
pkg=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
root=$(cd "$pkg/../.." && pwd)
out=${LMS_FUZZ_BUILD_DIR:-$root/build/fuzz}
cxx=${CXX_FUZZ:-clang++-14}
flags=(-std=c++17 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=undefined -I "$pkg/include")

build() {  # build TARGET -> $out/fuzz_TARGET
  local t=$1 srcs=("$pkg"/src/protocol/*.cpp)
  if [[ $t == emulator ]]; then
    srcs+=("$pkg/src/emulator/emulator_device.cpp" "$pkg/src/emulator/wire_pacer.cpp"
      "$pkg/src/emulator/orchard_scene.cpp")
  fi
  echo "building $out/fuzz_$t with $cxx" >&2
  "$cxx" "${flags[@]}" "$pkg/fuzz/fuzz_$t.cpp" "${srcs[@]}" -o "$out/fuzz_$t" -lpthread
}

seed() {  # seed TARGET DIR
  local t=$1 dir=$2
  if [[ $t == decoder ]]; then
    # One seed per recorded telegram, plus the whole recording as one stream; the
    # leading byte is the harness's mode byte (0 = feed at once, 0x0b = 5-byte chunks, ACK pending).
    /usr/bin/python3 - "$pkg/test/data/realdevice-corpus.hex" "$dir" <<'PY'
import sys, pathlib
src, dst = sys.argv[1], pathlib.Path(sys.argv[2])
frames = [bytes.fromhex(l) for l in open(src) if l.strip() and not l.startswith('#')]
for i, f in enumerate(frames):
    (dst / ('frame_%03d' % i)).write_bytes(bytes([0]) + f)
(dst / 'stream_all').write_bytes((bytes([0]) + b''.join(frames))[:2048])
(dst / 'stream_chunked_ack').write_bytes(bytes([0x0b]) + b'\x06' + b''.join(frames[:20]))
PY
  else
    /usr/bin/python3 - "$pkg/fuzz/corpus/$t.hex" "$dir" <<'PY'
import sys, pathlib
src, dst = sys.argv[1], pathlib.Path(sys.argv[2])
lines = [l.split('#')[0].strip() for l in open(src)]
for i, l in enumerate(x for x in lines if x):
    (dst / ('seed_%03d' % i)).write_bytes(bytes.fromhex(l))
PY
  fi
}

read -r -a extra <<< "${LMS_FUZZ_FLAGS:-}"
status=0
for t in "${targets[@]}"; do
  [[ -f $pkg/fuzz/fuzz_$t.cpp ]] || { echo "unknown fuzz target: $t" >&2; exit 2; }
  # The decoder keeps the corpus directory it always had.
  if [[ $t == decoder ]]; then corpus=$out/corpus; else corpus=$out/corpus-$t; fi
  seeds=$out/seeds-$t
  [[ $t == decoder ]] && seeds=$out/seeds
  mkdir -p "$seeds" "$corpus" "$out/artifacts"
  build "$t"
  seed "$t" "$seeds"
  echo "fuzzing $t for ${seconds}s" >&2
  "$out/fuzz_$t" -max_total_time="$seconds" -max_len=2048 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$out/artifacts/$t-" "${extra[@]}" "$corpus" "$seeds" || status=1
done
exit $status

#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# Build the LMS 2xx decoder fuzzer (libFuzzer + ASan + UBSan) and run it.
#   src/sick_lms_driver/fuzz/run.sh SECONDS
# Build output goes to $LMS_FUZZ_BUILD_DIR (default: <repo>/build/fuzz).
# The corpus is seeded from test/data/realdevice-corpus.hex. Exits non-zero
# if the fuzzer finds a crash, a leak or undefined behaviour.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

seconds=${1:-60}
pkg=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
root=$(cd "$pkg/../.." && pwd)
out=${LMS_FUZZ_BUILD_DIR:-$root/build/fuzz}
mkdir -p "$out/seeds" "$out/corpus" "$out/artifacts"

cxx=${CXX_FUZZ:-clang++-14}
echo "building $out/fuzz_decoder with $cxx" >&2
"$cxx" -std=c++17 -O1 -g -fno-omit-frame-pointer \
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I "$pkg/include" \
  "$pkg/fuzz/fuzz_decoder.cpp" "$pkg"/src/protocol/*.cpp \
  -o "$out/fuzz_decoder"

# One seed per recorded telegram, plus the whole recording as one stream;
# the leading byte is the harness's mode byte (0 = feed at once, 0x0b = 5-byte chunks, ACK pending).
/usr/bin/python3 - "$pkg/test/data/realdevice-corpus.hex" "$out/seeds" <<'PY'
import sys, pathlib
src, dst = sys.argv[1], pathlib.Path(sys.argv[2])
frames = [bytes.fromhex(l) for l in open(src) if l.strip() and not l.startswith('#')]
for i, f in enumerate(frames):
    (dst / ('frame_%03d' % i)).write_bytes(bytes([0]) + f)
(dst / 'stream_all').write_bytes((bytes([0]) + b''.join(frames))[:2048])
(dst / 'stream_chunked_ack').write_bytes(bytes([0x0b]) + b'\x06' + b''.join(frames[:20]))
PY

echo "fuzzing for ${seconds}s" >&2
"$out/fuzz_decoder" -max_total_time="$seconds" -max_len=2048 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$out/artifacts/" "$out/corpus" "$out/seeds"

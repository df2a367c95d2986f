#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
# build_libpng.sh DIR URL SHA256 CC - libpng built from its source with the
# fuzzer's coverage instrumentation (no sanitizers in libpng itself: its
# own code is fuzzed upstream; ours keeps ASan and UBSan), so that the PNG
# harness sees the decoder's branches and not only our reader's.  The source
# is Debian 12's own libpng (1.6.39, the version the project links), fetched
# from the Debian archive and checked against its SHA-256.  Never fails: when
# the source cannot be had (no network, a wrong checksum, no compiler), it
# says so and the harnesses link the system's libpng, uninstrumented.
set -u
dir=$1 url=$2 sum=$3 cc=$4
mkdir -p "$dir"
rm -f "$dir/libpng.a"
tarball="$dir/libpng.tar.gz"
if ! python3 - "$url" "$tarball" "$sum" <<'EOF'
import hashlib, sys, urllib.request
url, out, want = sys.argv[1:4]
try:
    data = urllib.request.urlopen(url, timeout=60).read()
except Exception as e:
    sys.exit("cannot fetch %s: %s" % (url, e))
if hashlib.sha256(data).hexdigest() != want:
    sys.exit("%s: SHA-256 differs from %s" % (url, want))
open(out, "wb").write(data)
EOF
then
    echo "build_libpng: the fuzzers link the system's libpng (not instrumented)"
    exit 0
fi
rm -rf "$dir/src" && mkdir -p "$dir/src" &&
    tar xzf "$tarball" -C "$dir/src" --strip-components=1 &&
    cp "$dir/src/scripts/pnglibconf.h.prebuilt" "$dir/src/pnglibconf.h" || {
    echo "build_libpng: cannot unpack $tarball; the system's libpng is used"; exit 0; }
objs=""
for f in png pngerror pngget pngmem pngpread pngread pngrio pngrtran pngrutil pngset \
         pngtrans pngwio pngwrite pngwtran pngwutil; do
    if ! "$cc" -O1 -g -fsanitize=fuzzer-no-link -I"$dir/src" -c "$dir/src/$f.c" \
            -o "$dir/$f.o"; then
        echo "build_libpng: $f.c did not compile; the system's libpng is used"; exit 0
    fi
    objs="$objs $dir/$f.o"
done
# shellcheck disable=SC2086
ar rcs "$dir/libpng.a" $objs && echo "build_libpng: $dir/libpng.a (libpng 1.6.39, instrumented)"
exit 0

#!/bin/bash -eu
# Builds every fuzz target into $OUT with its seed corpus, as ClusterFuzzLite
# and OSS-Fuzz expect ($SRC: the sources, $OUT: where the fuzzers go). To try
# it outside their image: SRC=/some/dir (holding rayproof/) OUT=/other/dir
# bash .clusterfuzzlite/build.sh
cd "$SRC/rayproof"
scripts/fuzz-seeds.sh
# The base image sets the sanitizer flags; elsewhere cargo-fuzz's defaults apply.
cargo +nightly fuzz build -O
release=fuzz/target/x86_64-unknown-linux-gnu/release
for t in $(cargo +nightly fuzz list); do
  cp "$release/$t" "$OUT/"
  if [ -d "fuzz/corpus/$t" ]; then
    (cd "fuzz/corpus/$t" && zip -q -r "$OUT/${t}_seed_corpus.zip" .)
  fi
done

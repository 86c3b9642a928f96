#!/usr/bin/env bash
# Turns a fuzz crash (or any fuzz input) into a minimised corpus entry with
# `expect` filled in from the exact oracle:
#   scripts/crash-to-corpus.sh TARGET fuzz/artifacts/TARGET/crash-... ["note"]
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:?usage: crash-to-corpus.sh TARGET ARTIFACT [NOTE]}
artifact=${2:?usage: crash-to-corpus.sh TARGET ARTIFACT [NOTE]}
note=${3:-found by the $target fuzz target}
case_line=$(cargo run -q --manifest-path fuzz/Cargo.toml --example to_case -- "$target" "$artifact")
echo "$case_line" | cargo run -q --release -- corpus add - --note "$note" --topic fuzz

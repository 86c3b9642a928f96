#!/usr/bin/env bash
# Makes the fuzz seed corpora fuzz/corpus/TARGET/ from the curated corpus:
# each case line becomes a seed (prefixed by a 0 byte, the targets' "case
# line" mode); case_parser gets the lines as they are; scene_parser gets
# the shipped scenes (text and JSON) and a small OBJ.
set -euo pipefail
cd "$(dirname "$0")/.."
# A test's seeds are its corpus folder's cases (corpus/TEST/ holds them).
for dir in corpus/*/; do
  target=$(basename "$dir")
  mkdir -p "fuzz/corpus/$target"
  for f in corpus/"$target"/*.jsonl; do
    [ -e "$f" ] || continue
    while IFS= read -r line; do
      [ -n "$line" ] || continue
      h=$(printf '%s' "$line" | sha1sum | cut -c1-16)
      { printf '\0'; printf '%s' "$line"; } > "fuzz/corpus/$target/seed-$h"
    done < "$f"
  done
done
mkdir -p fuzz/corpus/case_parser
for f in corpus/*/*.jsonl; do
  [ -e "$f" ] || continue
  while IFS= read -r line; do
    [ -n "$line" ] || continue
    h=$(printf '%s' "$line" | sha1sum | cut -c1-16)
    printf '%s\n' "$line" > "fuzz/corpus/case_parser/seed-$h"
  done < "$f"
done
mkdir -p fuzz/corpus/scene_parser
for f in scenes/*.txt scenes/*.json; do
  [ -e "$f" ] || continue
  cp "$f" "fuzz/corpus/scene_parser/seed-$(basename "$f")"
done
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf -1 -2 -3\n' > fuzz/corpus/scene_parser/seed-square.obj
# The third hostile trial's inputs (issue 29), small enough to mutate: an
# OBJ opening with a UTF-8 byte-order mark (it once dropped the first
# vertex), one face line fanned over 300 vertices (a 40 MB fan took
# 2.7 GB), and a case line whose object has 2,000 keys, then the same with
# a key given twice at the end (the duplicate check was quadratic).
printf '\357\273\277v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > fuzz/corpus/scene_parser/seed-bom.obj
{ for i in $(seq 0 299); do printf 'v %d %d 0\n' "$i" $((i * i % 7)); done
  printf 'f'; for i in $(seq 1 300); do printf ' %d' "$i"; done; printf '\n'; } > fuzz/corpus/scene_parser/seed-fan.obj
keys=$(for i in $(seq 0 1999); do printf '"k%d":%d,' "$i" "$i"; done)
printf '{"query":"slab","ray":{"origin":[0,0,0],"dir":[1,0,0]},"box":{"min":[1,-1,-1],"max":[2,1,1]},"note":{%s"end":0}}\n' "$keys" > fuzz/corpus/case_parser/seed-many-keys
printf '{"query":"slab","ray":{"origin":[0,0,0],"dir":[1,0,0]},"box":{"min":[1,-1,-1],"max":[2,1,1]},"note":{%s"k0":0}}\n' "$keys" > fuzz/corpus/case_parser/seed-many-keys-dup
echo "seeded: $(for t in $(ls fuzz/corpus); do printf '%s=%s ' "$t" "$(ls fuzz/corpus/$t | grep -c '^seed-' || true)"; done)"

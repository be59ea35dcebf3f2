#!/bin/sh
# Build a >= 1000-file damaged corpus from a valid tissue and run the core
# reader over it (check_reader asserts every refusal names the file).
set -eu
write_sample=$1 check_reader=$2 make_corpus=$3
dir=$(mktemp -d /tmp/ev_corpus_XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$write_sample" "$dir/valid.h5"
/usr/bin/python3 "$make_corpus" "$dir/valid.h5" "$dir/corpus" --seed 1
"$check_reader" "$dir/corpus/manifest.tsv"

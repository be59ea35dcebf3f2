#!/bin/sh
# The damaged-input corpus through the tools themselves (issue 6): for every
# input that must be refused, epivae-analyze and epivae-relax3d exit 1 with
# exactly one stderr line naming the file, and leave no output file.
# usage: tools_corpus.sh WRITE_SAMPLE MAKE_CORPUS RELAX3D ANALYZE
set -u
write_sample=$1 make_corpus=$2
RELAX=$(readlink -f "$3") ANA=$(readlink -f "$4")
dir=$(mktemp -d /tmp/ev_tcorpus_XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$write_sample" "$dir/valid.h5" >/dev/null
/usr/bin/python3 "$make_corpus" "$dir/valid.h5" "$dir/c" --seed 2 >/dev/null
cd "$dir"
n=0 ok=0 bad=0
while IFS="$(printf '\t')" read -r path cat expect; do
  [ "$expect" = refuse ] || continue
  for tool in ana relax; do
    n=$((n + 1))
    rm -f out.h5
    if [ $tool = ana ]; then "$ANA" "$path" -o out.h5 > /dev/null 2> err.txt; rc=$?
    else "$RELAX" "$path" --model projected --p0-sweep 3.7:3.8:2 --max-steps 10 -o out.h5 --quiet > /dev/null 2> err.txt; rc=$?; fi
    if [ $rc -eq 1 ] && [ "$(wc -l < err.txt)" -eq 1 ] && grep -qF "$path" err.txt && [ ! -e out.h5 ] \
       && [ -z "$(ls -A | grep -v -e '^c$' -e '^valid.h5$' -e '^err.txt$')" ]; then
      ok=$((ok + 1))
    else
      bad=$((bad + 1))
      [ $bad -le 10 ] && echo "WRONG: $tool on $path ($cat): exit $rc: $(head -3 err.txt)"
    fi
  done
done < c/manifest.tsv
echo "tools corpus: $n tool runs on damaged inputs, $ok refused correctly, $bad wrong"
[ $bad -eq 0 ] && [ $n -ge 2000 ]

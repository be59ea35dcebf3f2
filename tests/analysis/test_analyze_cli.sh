#!/bin/sh
# epivae-analyze end to end on synthetic files: summary values, multi-file
# table and mean-field checks, -o/--tsv/--json outputs, stdin, determinism,
# and the error contract (bad input: exit 1 naming the file, no output left;
# bad arguments: exit 2).
# usage: test_analyze_cli.sh EPIVAE_ANALYZE WRITE_FIXTURES
set -u
A=$1
W=$2
TEST_TAG=cli
. "$(dirname "$0")/testlib.sh"
# value of "key: value" in file $2
val() { sed -n "s/^$1: //p" "$2" | head -n 1; }
# |a - b| <= tol
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a == a && d <= t) }'; }

"$W" "$D" || { echo "cannot write fixtures"; exit 1; }
q6=3.7224194364083982

# tissue
"$A" "$D/hex.h5" > "$D/t.txt" 2> "$D/t.err" && ok "tissue exit 0" || bad "tissue exit"
[ "$(val d "$D/t.txt")" = 0 ] && ok "hex d = 0" || bad "hex d: $(val d "$D/t.txt")"
[ "$(val mean_n "$D/t.txt")" = 6 ] && ok "hex <n> = 6" || bad "hex <n>"
[ "$(val P_n "$D/t.txt")" = "6:1" ] && ok "hex P(6) = 1" || bad "hex P(n)"
near "$(val shape_max "$D/t.txt")" $q6 1e-9 && near "$(val shape_min "$D/t.txt")" $q6 1e-9 && ok "shape = q6" || bad "shape"
near "$(val sk_peak_k "$D/t.txt")" 6.751722099 1e-6 && ok "S(k) peak at 4pi/(sqrt3 a_c)" || bad "S(k) peak $(val sk_peak_k "$D/t.txt")"

# p0 sweep
"$A" "$D/hex_p0.h5" > "$D/s.txt" 2> "$D/s.err" && ok "sweep exit 0" || bad "sweep exit"
near "$(val q_min "$D/s.txt")" $q6 1e-6 && ok "q_min = q6" || bad "q_min $(val q_min "$D/s.txt")"
near "$(val q_star "$D/s.txt")" $q6 1e-4 && ok "q* = q6" || bad "q* $(val q_star "$D/s.txt")"
near "$(val xi_star "$D/s.txt")" 0.9306048591 1e-4 && ok "xi* = q*/4" || bad "xi*"
near "$(val S0_star "$D/s.txt")" 5.719105787 1e-4 && ok "S0* from q*" || bad "S0* $(val S0_star "$D/s.txt")"

# stdin
cat "$D/hex_p0.h5" | "$A" - > "$D/s2.txt" 2>/dev/null && [ "$(val q_star "$D/s2.txt")" = "$(val q_star "$D/s.txt")" ] &&
    [ "$(val file "$D/s2.txt")" = "<stdin>" ] && ok "stdin" || bad "stdin"

# several files: table and mean field
"$A" --quiet --tsv "$D/tsv" "$D"/hex_xi_*.h5 "$D"/gamma_*.h5 "$D/hex.h5" > "$D/m.txt" 2> "$D/m.err" && ok "multi exit 0" || bad "multi exit: $(cat "$D/m.err")"
near "$(val Xi_half_beta "$D/m.txt")" 0.5 0.01 && ok "window exponent beta = 1/2: $(val Xi_half_beta "$D/m.txt") +- $(val Xi_half_beta_err "$D/m.txt")" || bad "beta $(val Xi_half_beta "$D/m.txt")"
near "$(val Xi_half_a "$D/m.txt")" 1.16742 0.02 && ok "window amplitude a: $(val Xi_half_a "$D/m.txt") (theory 1.1674)" || bad "a $(val Xi_half_a "$D/m.txt")"
near "$(val Xi_half_corr_beta "$D/m.txt")" 0.5 0.001 && near "$(val Xi_half_corr_a "$D/m.txt")" 1.16741 0.002 &&
    near "$(val Xi_half_local_beta0 "$D/m.txt")" 0.5 0.001 &&
    ok "corrected window fit: beta $(val Xi_half_corr_beta "$D/m.txt"), a $(val Xi_half_corr_a "$D/m.txt"); local beta0 $(val Xi_half_local_beta0 "$D/m.txt")" ||
    bad "corrected window fit: beta $(val Xi_half_corr_beta "$D/m.txt") a $(val Xi_half_corr_a "$D/m.txt")"
near "$(val chi_ratio "$D/m.txt")" 2 0.01 && ok "chi-/chi+ = $(val chi_ratio "$D/m.txt")" || bad "chi ratio $(val chi_ratio "$D/m.txt")"
near "$(val isotherm_c "$D/m.txt")" 3.1539 0.1 && ok "isotherm c = $(val isotherm_c "$D/m.txt")" || bad "isotherm $(val isotherm_c "$D/m.txt")"
[ -f "$D/tsv/table.tsv" ] && [ "$(wc -l < "$D/tsv/table.tsv")" -eq 10 ] && head -n 1 "$D/tsv/table.tsv" | grep -q "^file	schema" &&
    ok "table.tsv: header + 9 rows" || bad "table.tsv"
[ -f "$D/tsv/file000_steps.tsv" ] && [ -f "$D/tsv/mean_field_window.tsv" ] && [ -f "$D/tsv/mean_field_window_local.tsv" ] && [ -f "$D/tsv/file008_sidedness.tsv" ] &&
    ok "per-file TSV tables" || bad "per-file TSV"
"$A" --table "$D/hex.h5" "$D/hex_p0.h5" > "$D/table.tsv" && [ "$(wc -l < "$D/table.tsv")" -eq 3 ] && ok "--table" || bad "--table"

# HDF5 output, determinism, pipe
"$A" -o "$D/a.h5" "$D/hex.h5" "$D/hex_p0.h5" > /dev/null && mv "$D/a.h5" "$D/b.h5" &&
    "$A" -o "$D/a.h5" "$D/hex.h5" "$D/hex_p0.h5" > /dev/null &&
    cmp -s "$D/a.h5" "$D/b.h5" && ok "same inputs, same bytes" || bad "determinism"
"$A" -o - "$D/hex.h5" > "$D/c.h5" 2> "$D/c.err" && head -c 4 "$D/c.h5" | od -c | grep -q "H   D   F" &&
    grep -q "^d: 0" "$D/c.err" && ok "-o -: HDF5 on stdout, summary on stderr" || bad "-o -"
if $PY -c "import h5py" 2>/dev/null; then
    $PY - "$D/a.h5" <<'PYEOF' && ok "HDF5 layout" || bad "HDF5 layout"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
a = f.attrs
def s(x): return x.decode() if isinstance(x, bytes) else x
assert s(a["schema"]) == "epivae-analysis" and a["schema_version"] == 1
assert abs(f["files/001"].attrs["q_star"] - 3.7224194364) < 1e-4
assert list(f["files/000/sidedness/P"][:]) == [1.0]
assert s(f["table/files/file"][1]).endswith("hex_p0.h5")
assert "threshold" in a and "command" in a
PYEOF
    "$A" --quiet --json "$D/hex.h5" "$D/gamma_m.h5" "$D/gamma_p.h5" | $PY -c "import json,sys; j=json.load(sys.stdin); assert len(j['files'])==3 and 'chi_ratio' in j['mean_field']" &&
        ok "--json parses" || bad "--json"
fi

# bad input: exit 1, file named, no output left
for f in wrong_schema.h5 no_schema.h5 missing.h5 notes.txt nonexistent.h5; do
    "$A" -o "$D/out.h5" "$D/hex.h5" "$D/$f" > /dev/null 2> "$D/e.txt"
    rc=$?
    if [ $rc -eq 1 ] && grep -q "$f" "$D/e.txt" && [ ! -e "$D/out.h5" ] && [ "$(wc -l < "$D/e.txt")" -ge 1 ]; then
        ok "bad input $f: $(cat "$D/e.txt")"
    else
        bad "bad input $f (rc $rc): $(cat "$D/e.txt")"
    fi
done
grep -q "/sweep/cell_p" "$D/e.txt" 2>/dev/null || true
"$A" "$D/missing.h5" 2>&1 >/dev/null | grep -q "missing dataset /sweep/cell_p" && ok "missing dataset named" || bad "missing dataset message"
ls "$D"/.out.h5.tmp* > /dev/null 2>&1 && bad "temporary file left" || ok "no temporary file left"

# bad arguments: exit 2, one "prog: message" line first
for args in "--bins 0 x" "--threshold -1 x" "--bogus x" "" "--step 1 --xi 1 x" "- -"; do
    # shellcheck disable=SC2086
    "$A" $args > /dev/null 2> "$D/e.txt" < /dev/null
    rc=$?
    [ $rc -eq 2 ] && head -n 1 "$D/e.txt" | grep -q "^epivae-analyze: " && ok "bad args '$args'" || bad "bad args '$args' rc $rc"
done
"$A" --help | grep -q "^Usage: epivae-analyze" && ok "--help" || bad "--help"
"$A" --version | grep -q "^epivae-analyze " && ok "--version" || bad "--version"

finish

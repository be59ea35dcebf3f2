#!/bin/sh
# Checkpoints of a sweep (--checkpoint, --resume; ev_relax_sweep_ckpt): a
# sweep stopped and resumed, once or several times, ends in the same bytes as
# the sweep never stopped. Stops at chosen states (EPIVAE_STOP_AFTER=N: the
# tool sends itself SIGTERM after its N-th finished state) in the values, the
# --refine bisection and after collapsed states: projected p0 sweep, 3D xi
# sweeps with Newton (whose factor and curvature pairs carry over from state
# to state) and with FIRE and --perturb (the random stream); a real SIGTERM
# and SIGINT in the middle of a state (exit 143 / 130, checkpoint written, no
# output, no temporary file). A run with --checkpoint writes the same bytes
# as one without and removes its checkpoint; a checkpoint of another run, a
# missing one or a file that is not one is refused (exit 1, file named, no
# output).
set -u
B=${EPIVAE_BUILD:?}
R=$B/relax3d/epivae-relax3d
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
cd "$T" || exit 1
"$B/generator/epivae-generate" --preset d0.437 --nx 8 --ny 8 --seed 2 --melt-time 200 --relax-time 200 \
    -o t8.h5 --quiet || { echo "FAIL: cannot make the 8x8 tissue"; exit 1; }
"$B/generator/epivae-generate" --preset d0.493 --nx 16 --ny 16 --melt-time 100 --relax-time 100 --seed 1 \
    -o t16.h5 --quiet || { echo "FAIL: cannot make the 16x16 tissue"; exit 1; }

# Every run writes out.h5 in a folder of its own (the output's provenance names the output), input ../
same() { # same NAME DIR1 DIR2: the two outputs are byte-identical
    if cmp -s "$2/out.h5" "$3/out.h5"; then ok "$1: same bytes"
    else bad "$1: outputs differ"; h5diff -c "$2/out.h5" "$3/out.h5" 2>&1 | head -5; fi
}
notmp() { [ -z "$(ls -A "$1" | grep '\.tmp\.')" ]; }

# chain NAME "N1 N2 ..." ARGS: the uninterrupted run in NAME.u, then in NAME.c a run stopped after
# state N1, resumed and stopped after N2, ..., resumed to the end
chain() {
    name=$1 stops=$2
    shift 2
    mkdir "$name.u" "$name.c"
    (cd "$name.u" && "$R" "$@" -o out.h5 --quiet 2> err) || { bad "$name: uninterrupted run: $(cat "$name.u/err")"; return; }
    res=""
    for n in $stops; do
        (cd "$name.c" && EPIVAE_STOP_AFTER=$n "$R" "$@" -o out.h5 --quiet --checkpoint ck.h5 $res 2> err)
        rc=$?
        if [ $rc -eq 143 ] && [ -e "$name.c/ck.h5" ] && [ ! -e "$name.c/out.h5" ] && notmp "$name.c" &&
            grep -q "holds the sweep after $n finished state" "$name.c/err"; then :
        else bad "$name: stop after $n: exit $rc, $(ls "$name.c"), $(cat "$name.c/err")"; return; fi
        res="--resume ck.h5"
    done
    (cd "$name.c" && "$R" "$@" -o out.h5 --quiet --checkpoint ck.h5 --resume ck.h5 2> err) ||
        { bad "$name: last resume: $(cat "$name.c/err")"; return; }
    [ -e "$name.c/ck.h5" ] && bad "$name: checkpoint left after the output was written"
    same "$name (stopped after $stops)" "$name.u" "$name.c"
}

P0="../t8.h5 --model projected --p0-sweep 3.7:3.95:26 --refine 1e-4" # 26 states + 7 by bisection
chain p0 "3 10 28 31" $P0
chain xi "4 20 30" ../t8.h5 --S0 5.9 --xi-sweep 0.5:2.0:25 --refine 1e-3
chain fire "4 13" ../t8.h5 --S0 5.9 --xi-sweep 0.5:2.0:25 --minimizer fire --perturb 0.001
# with a tiny critical budget: critical candidates away from a crossing, relaxed on after the bisection
# (states 38 and 39 of the 37 rows)
chain settle "5 30 38 39" ../t8.h5 --S0 5.9 --xi-sweep 0.5:2.0:25 --refine 1e-3 --critical-budget 10
chain asym "2 5" ../t8.h5 --S0 5.8 --asymmetric --xi-sweep 0.8:1.0:8 --perturb 0.001 --kP 1 --L0 3.6
# 13 states + 8 by bisection, 3 of them with collapsed sides (the next state restarts from an earlier one)
C16="../t16.h5 --model projected --S0 6.3 --gamma 0 --xi-sweep 0.2:2.6:13 --refine 0.02 --perturb 0.001 --ftol 1e-09"
chain cusps "2 13 17" $C16

# a checkpointed run that is not stopped: the same bytes as without, no checkpoint left
mkdir plain.c
(cd plain.c && "$R" $P0 -o out.h5 --quiet --checkpoint ck.h5 --checkpoint-interval 0) || bad "checkpointed run"
[ ! -e plain.c/ck.h5 ] && notmp plain.c && ok "checkpoint removed after the output" || bad "left: $(ls -a plain.c)"
same "run with --checkpoint" p0.u plain.c

# real signals in the middle of a state: sent once the first checkpoint is there, while the second
# state (more than 50 Newton iterations: the run stops at its monitor check) is relaxed
for sig in TERM INT; do
    want=143
    [ $sig = INT ] && want=130
    mkdir "sig$sig"
    cd "sig$sig"
    "$R" $C16 -o out.h5 --quiet --checkpoint ck.h5 --checkpoint-interval 0 2> err &
    pid=$!
    k=0
    while [ ! -e ck.h5 ] && [ $k -lt 600 ] && kill -0 $pid 2> /dev/null; do sleep 0.05; k=$((k + 1)); done
    kill -$sig $pid 2> /dev/null
    wait $pid
    rc=$?
    cd ..
    if [ $rc -eq $want ] && [ -e "sig$sig/ck.h5" ] && [ ! -e "sig$sig/out.h5" ] && notmp "sig$sig"; then
        ok "SIG$sig: exit $rc, checkpoint, no output ($(cat "sig$sig/err"))"
    elif [ $rc -eq 0 ]; then
        echo "note: SIG$sig came after the sweep had finished"
    else
        bad "SIG$sig: exit $rc (want $want), $(ls "sig$sig"), $(cat "sig$sig/err")"
    fi
    if [ -e "sig$sig/ck.h5" ]; then
        (cd "sig$sig" && "$R" $C16 -o out.h5 --quiet --checkpoint ck.h5 --resume ck.h5) || bad "SIG$sig: resume"
    fi
    same "SIG$sig, resumed" cusps.u "sig$sig"
done

# refused: a checkpoint of another run, none, not a checkpoint; --checkpoint -
mkdir ref
(cd ref && EPIVAE_STOP_AFTER=3 "$R" $P0 -o out.h5 --quiet --checkpoint ck.h5 2> /dev/null)
refuse() { # refuse NAME WANT_RC PATTERN ARGS...: exit WANT_RC, one line naming the problem (and a hint for
    # a usage error), no output
    name=$1 want=$2 pat=$3
    shift 3
    (cd ref && "$R" "$@" -o x.h5 --quiet 2> err)
    rc=$?
    lines=1
    [ "$want" -eq 2 ] && lines=2
    if [ $rc -eq "$want" ] && [ ! -e ref/x.h5 ] && [ "$(wc -l < ref/err)" -eq $lines ] &&
        head -1 ref/err | grep -q -- "$pat"; then
        ok "$name refused: $(cat ref/err)"
    else bad "$name: exit $rc (want $want), $(cat ref/err)"; fi
}
refuse "another run's checkpoint" 1 "ck.h5: the checkpoint is of another run" $P0 --seed 2 --resume ck.h5
refuse "another run's checkpoint (values)" 1 "ck.h5: the checkpoint is of another run" \
    ../t8.h5 --model projected --p0-sweep 3.7:3.96:26 --refine 1e-4 --resume ck.h5
refuse "a missing checkpoint" 1 "none.h5" $P0 --resume none.h5
(cd ref && "$R" ../t8.h5 --model projected --p0-sweep 3.7:3.8:3 -o sweep.h5 --quiet) || bad "a sweep file"
refuse "a sweep file as checkpoint" 1 "sweep.h5" $P0 --resume sweep.h5
refuse "--checkpoint -" 2 "need a file" $P0 --checkpoint -
[ -e ref/ck.h5 ] && ok "a refused resume leaves the checkpoint" || bad "checkpoint gone after refusals"

[ $fail -eq 0 ] && echo PASS || echo FAIL
exit $fail

# Sourced by the analysis shell tests: a scratch folder $D (removed at exit),
# the ok/bad reporters with their failure count, and finish (the exit status).
# usage: TEST_TAG=name; . "$(dirname "$0")/testlib.sh"
PY=/usr/bin/python3
D=$(mktemp -d "/tmp/ev_test_${TEST_TAG:-analysis}_XXXXXX")
trap 'rm -rf "$D"' EXIT
fails=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails + 1)); }
finish() {
    echo "$fails failure(s)"
    [ "$fails" -eq 0 ]
}

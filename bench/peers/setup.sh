# Sourced by the peer scripts (compare.sh, python.sh): the directories (HERE, ROOT, TARGET),
# the Python to run (PY: $PYTHON, default python3) and a scratch directory (tmp) removed on exit.
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
PY=${PYTHON:-python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

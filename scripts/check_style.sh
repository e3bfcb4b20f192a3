#!/usr/bin/env bash
# Style gate of CI: clang-format over every C++ file of the tree (no difference allowed) and
# clang-tidy with the checks of .clang-tidy over the project's sources (no finding allowed).
# Needs build/release/compile_commands.json (scripts/build.sh release). `--format` runs only
# the formatting check, `--fix-format` rewrites the files, `--all` also tidies the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cc' '*.h')
case "${1:-}" in
  --fix-format)
    clang-format -i "${files[@]}"
    exit 0
    ;;
esac
if ! clang-format --dry-run --Werror "${files[@]}" 2> /tmp/stereoped-format.$$; then
  grep -m 20 "error:" /tmp/stereoped-format.$$ >&2 || true
  rm -f /tmp/stereoped-format.$$
  echo "check_style: files differ from .clang-format; run scripts/check_style.sh --fix-format" >&2
  exit 1
fi
rm -f /tmp/stereoped-format.$$
echo "check_style: clang-format clean (${#files[@]} files)"
[ "${1:-}" = "--format" ] && exit 0

db=build/release/compile_commands.json
if [ ! -f "$db" ]; then
  echo "check_style: $db missing; run scripts/build.sh release first" >&2
  exit 1
fi
# The translation units of the libraries and the subcommands (the tests and benchmarks are
# checked with `--all`: it doubles the ~5 min this takes on two cores). The per-ISA builds of
# the verifier's GEMM kernel carry GCC-only flags and are the same source as its generic build.
scope="${1:-}"
filtered=$(mktemp -d)
python3 - "$PWD" "$scope" "$filtered/compile_commands.json" <<'PY'
import json, re, sys
root, scope, out = sys.argv[1], sys.argv[2], sys.argv[3]
dirs = "app|calib|detector|eval|groundplane|io|pipeline|reports|stereo|stereoped|training|verifier"
if scope == "--all":
    dirs += "|tests|benchmarks|examples"
keep = re.compile("^" + re.escape(root) + "/(" + dirs + ")/")
db = json.load(open(root + "/build/release/compile_commands.json"))
db = [e for e in db if keep.match(e["file"]) and "-fno-gnu-unique" not in e.get("command", "")]
json.dump(db, open(out, "w"))
print("check_style: clang-tidy over %d translation units" % len(db))
PY
log=$(mktemp)
if ! run-clang-tidy -quiet -p "$filtered" -j "$(nproc)" > "$log" 2>&1; then
  sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -E "(warning|error):" | sort -u | head -50 >&2
  echo "check_style: clang-tidy findings (full log: $log)" >&2
  rm -rf "$filtered"
  exit 1
fi
rm -rf "$filtered" "$log"
echo "check_style: clang-tidy clean"

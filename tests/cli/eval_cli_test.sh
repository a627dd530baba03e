#!/usr/bin/env bash
# eval subcommand: golden numbers and bad-input behaviour (exit code 1, one-line message).
set -u
BIN=$1; DATA=$2; TMP=$3
rm -rf "$TMP"; mkdir -p "$TMP"
fail=0
check() {  # check <name> <expected exit> <regex on stdout+stderr> -- cmd...
  local name=$1 want=$2 re=$3; shift 4
  local out; out=$("$@" 2>&1); local rc=$?
  if [[ $rc -ne $want ]]; then echo "FAIL $name: exit $rc, want $want: $out"; fail=1; return; fi
  if ! grep -Eq -- "$re" <<<"$out"; then echo "FAIL $name: output does not match /$re/: $out"; fail=1; return; fi
  local lines; lines=$(grep -c . <<<"$out")
  if [[ $want -ne 0 && $lines -ne 1 ]]; then echo "FAIL $name: error is $lines lines: $out"; fail=1; return; fi
  echo "ok   $name"
}
G=$DATA/ape_golden/rpg_bin
check golden_se3_json 0 '"rmse": 0\.022695,' -- "$BIN" eval --ref $G/groundtruth.txt --est $G/estimate.txt --align se3 --json
check golden_pairs 0 '"pairs": 1573' -- "$BIN" eval --ref $G/groundtruth.txt --est $G/estimate.txt --json
check human 0 'rmse  0\.022695' -- "$BIN" eval --ref $G/groundtruth.txt --est $G/estimate.txt
check missing_file 1 'cannot open.*nope\.txt' -- "$BIN" eval --ref $TMP/nope.txt --est $G/estimate.txt
printf '0 1 2 3 0 0 1\n' > $TMP/seven.txt
check seven_fields 1 'seven\.txt:1: expected 8 fields' -- "$BIN" eval --ref $TMP/seven.txt --est $G/estimate.txt
printf '0 1 2 3 0 0 0 1\n1 1 2 3 0 zero 0 1\n' > $TMP/nonnum.txt
check non_numeric 1 "nonnum\.txt:2: field 6 'zero'" -- "$BIN" eval --ref $TMP/nonnum.txt --est $G/estimate.txt
: > $TMP/empty.txt
check empty_file 1 'empty\.txt: no poses' -- "$BIN" eval --ref $TMP/empty.txt --est $G/estimate.txt
printf '5 0 0 0 0 0 0 1\n6 1 0 0 0 0 0 1\n' > $TMP/far.txt
check no_pairs 1 'no pose pairs associate' -- "$BIN" eval --ref $TMP/far.txt --est $G/estimate.txt
check bad_align 2 "allowed values are none\|se3\|sim3\|origin" -- "$BIN" eval --ref $G/groundtruth.txt --est $G/estimate.txt --align foo
check missing_arg 2 'est' -- "$BIN" eval --ref $G/groundtruth.txt
exit $fail

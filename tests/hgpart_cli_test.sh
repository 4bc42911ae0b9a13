#!/usr/bin/env bash
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
#
# End-to-end tests of the hgpart CLI: exit codes (0 feasible, 2 bad input or usage, 3
# infeasible), one-line error messages that name file, line and defect, --json output, partition
# files (--partition-file, -w), the KaHyPar-style flags (-h FILE, -o km1|cut, -m, -t, -w,
# --preset-type, --version) and --demo. Run by CTest as
#   bash hgpart_cli_test.sh HGPART_BIN SHARED_DIR TEST_DATA_DIR
# Parts that need SHARED_DIR are skipped (with a message) when it is absent. The last line is
# "N passed, M failed"; the exit status is non-zero on any failure.
# shellcheck disable=SC2015  # "A && pass || fail" is safe here: pass always succeeds
set -u

if [ $# -ne 3 ]; then
  echo "usage: bash $0 HGPART_BIN SHARED_DIR TEST_DATA_DIR" >&2
  exit 2
fi
hgpart=$1
shared=$2/hypergraphs
data=$3

passed=0
failed=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Keeps a broken partitioner from hanging CTest.
limit=()
command -v timeout >/dev/null 2>&1 && limit=(timeout 300)

pass() { passed=$((passed + 1)); echo "ok    $1"; }
fail() { failed=$((failed + 1)); echo "FAIL  $1: $2"; }

# run ARGS...: runs hgpart; sets rc, out (stdout) and err (stderr).
run() {
  "${limit[@]}" "$hgpart" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  rc=$?
  out=$(cat "$tmp/stdout")
  err=$(cat "$tmp/stderr")
}

# expect_error NAME PHRASE ARGS...: exit 2, nothing on stdout, and stderr starts with
# "hgpart: error:" on a line that contains PHRASE.
expect_error() {
  local name=$1 phrase=$2
  shift 2
  run "$@"
  if [ "$rc" -ne 2 ]; then
    fail "$name" "exit $rc, expected 2 (stderr: $(head -n1 <<<"$err"))"
  elif [ -n "$out" ]; then
    fail "$name" "stdout not empty: $(head -n1 <<<"$out")"
  elif ! grep -q '^hgpart: error: ' <<<"$err"; then
    fail "$name" "no 'hgpart: error:' line on stderr: $(head -n1 <<<"$err")"
  elif ! grep '^hgpart: error: ' <<<"$err" | grep -qF -- "$phrase"; then
    fail "$name" "error line lacks '$phrase': $(grep '^hgpart: error: ' <<<"$err" | head -n1)"
  else
    pass "$name"
  fi
}

# expect_partition NAME ARGS...: exit 0 and, with --json added, one JSON object saying feasible.
expect_partition() {
  local name=$1
  shift
  run "$@" --json
  if [ "$rc" -ne 0 ]; then
    fail "$name" "exit $rc, expected 0 (stderr: $(head -n1 <<<"$err"))"
  elif ! is_one_json_object "$out" || ! grep -q '"feasible": true' <<<"$out"; then
    fail "$name" "no JSON object with \"feasible\": true on stdout: $(head -c 200 <<<"$out")"
  else
    pass "$name"
  fi
}

# is_one_json_object TEXT: exactly one JSON object (python3 when present, else a line check).
is_one_json_object() {
  if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import json,sys; d=json.load(sys.stdin); sys.exit(0 if isinstance(d, dict) else 1)' <<<"$1" 2>/dev/null
  else
    [ "$(wc -l <<<"$1")" -eq 1 ] && grep -qE '^\{.*\}$' <<<"$1"
  fi
}

# json_keys_present TEXT: every documented key appears.
json_keys_present() {
  local key
  for key in instance vertices nets pins k eps seed preset objective mode km1 cut imbalance feasible time_s read_s \
    fixed_vertices partition_files warnings; do
    grep -qF "\"$key\":" <<<"$1" || { echo "$key"; return 1; }
  done
}

# check_partition_file NAME FILE LINES K: LINES lines, each a part in [0, K).
check_partition_file() {
  local name=$1 file=$2 lines=$3 k=$4
  if [ ! -f "$file" ]; then
    fail "$name" "$file not written"
  elif [ "$(wc -l <"$file")" -ne "$lines" ]; then
    fail "$name" "$(wc -l <"$file") lines, expected $lines"
  elif awk -v k="$k" '!/^[0-9]+$/ || $1 >= k { bad = 1 } END { exit !bad }' "$file"; then
    fail "$name" "a line is not a part in [0, $k)"
  else
    pass "$name"
  fi
}

# recount HGR PART: "CUT KM1" of the partition, from the two files alone (net weights when the
# header's fmt is 1 or 11), to hold the reported figures against.
recount() {
  awk 'NR == FNR { part[FNR] = $1; next }
       /^%/ { next }
       !header { header = 1; nets = $1; weighted = (NF > 2 && $3 % 10 == 1); next }
       seen < nets {
         seen++; w = 1; first = 1
         if (weighted) { w = $1; first = 2 }
         delete present; lambda = 0
         for (i = first; i <= NF; i++) if (!(part[$i] in present)) { present[part[$i]] = 1; lambda++ }
         if (lambda > 1) cut += w
         km1 += w * (lambda - 1)
       }
       END { print cut + 0, km1 + 0 }' "$2" "$1"
}

# json_number TEXT KEY: the number after "KEY": in TEXT.
json_number() { grep -o "\"$2\": [0-9]*" <<<"$1" | head -n1 | awk '{ print $2 }'; }

# ---------------------------------------------------------------------------------------------
# Usage
# ---------------------------------------------------------------------------------------------

run --help
if [ "$rc" -ne 0 ]; then
  fail "--help exits 0" "exit $rc"
else
  missing=""
  for flag in -h --hypergraph -k -e -o -m -f --fixed --seed -t --threads --preset-type -w --partition-file --json --demo \
    --version --help; do
    grep -qE -- "(^|[ ,])$flag( |,|$)" <<<"$out" || missing="$missing $flag"
  done
  if [ -n "$missing" ]; then fail "--help lists every flag" "missing:$missing"; else pass "--help exits 0 and lists every flag"; fi
fi

expect_error "an unknown flag is a usage error" "unknown flag '--bogus'" --bogus
grep -q '^usage: ' <<<"$err" && pass "a usage error prints the usage" || fail "a usage error prints the usage" "no usage line"
expect_error "no arguments is a usage error" "no input file"
expect_error "a missing -k is a usage error" "-k K is required" "$data/comment_between_nets.hgr"
expect_error "-k without a value is a usage error" "needs a value" "$data/comment_between_nets.hgr" -k
expect_error "-k abc is a usage error" "expected an integer, got 'abc'" "$data/comment_between_nets.hgr" -k abc
expect_error "-k 0 is a usage error" "K must be in [1, " "$data/comment_between_nets.hgr" -k 0
expect_error "-k above the part limit is a usage error, not an out-of-memory crash" "K must be in [1, " "$data/comment_between_nets.hgr" -k 100000000
expect_error "a negative epsilon is a usage error" "EPS must be >= 0" "$data/comment_between_nets.hgr" -k 2 -e -0.5
expect_error "a non-numeric epsilon is a usage error" "expected a number" "$data/comment_between_nets.hgr" -k 2 -e 3%
expect_error "a negative seed is a usage error" "non-negative integer" "$data/comment_between_nets.hgr" -k 2 --seed -1
expect_error "an unknown preset is a usage error" "unknown preset 'best'" "$data/comment_between_nets.hgr" -k 2 --preset best
expect_error "a flag given twice is a usage error" "given twice" "$data/comment_between_nets.hgr" -k 2 -k 3
expect_error "a switch with a value is a usage error" "takes no value" "$data/comment_between_nets.hgr" -k 2 --json=1
expect_error "two input files are a usage error" "unexpected argument" "$data/comment_between_nets.hgr" "$data/comment_between_nets.hgr" -k 2
expect_error "--demo with an input file is a usage error" "--demo takes no input file" --demo "$data/comment_between_nets.hgr"
expect_error "--demo with -f is a usage error" "-f cannot be used with --demo" --demo -f "$data/fix_valid.fix"

# ---------------------------------------------------------------------------------------------
# Bad input files: exit 2 with "hgpart: error: FILE:LINE: reason"
# ---------------------------------------------------------------------------------------------

expect_error "a missing file exits 2 and names it" "$data/no_such_file.hgr: cannot open file" "$data/no_such_file.hgr" -k 2
expect_error "a directory as input exits 2" "is a directory" "$data" -k 2

# Fixtures in tests/data that are valid (all other .hgr files there are malformed).
valid_fixtures=(comment_between_nets.hgr crlf_line_endings.hgr no_final_newline.hgr duplicate_pins.hgr
  single_pin_nets.hgr trailing_content.hgr zero_weights.hgr two_digit_fmt.hgr tabs_and_trailing_spaces.hgr)
is_valid_fixture() {
  local v
  for v in "${valid_fixtures[@]}"; do [ "$v" = "$1" ] && return 0; done
  return 1
}

# FILE:LINE: phrase expected for each malformed fixture (LINE omitted when no line applies).
declare -A expected=(
  [pin_zero.hgr]="pin_zero.hgr:4: pin 0 is invalid"
  [pin_out_of_range.hgr]="pin_out_of_range.hgr:4: pin 4 > |V| = 3"
  [negative_pin.hgr]="negative_pin.hgr:2: pin -2 is invalid"
  [non_integer_pin.hgr]="non_integer_pin.hgr:2: pin '2x' is not an integer"
  [pin_overflow.hgr]="pin_overflow.hgr:2: pin 99999999999999999999 > |V| = 3"
  [empty_net.hgr]="empty_net.hgr:3: empty net"
  [whitespace_only_net.hgr]="whitespace_only_net.hgr:3: empty net"
  [net_weight_without_pins.hgr]="net_weight_without_pins.hgr:3: empty net"
  [bad_header.hgr]="bad_header.hgr:1: bad header"
  [header_missing_vertex_count.hgr]="header_missing_vertex_count.hgr:2: bad header"
  [header_negative_count.hgr]="header_negative_count.hgr:1: bad header: |E| = -1 is negative"
  [header_extra_token.hgr]="header_extra_token.hgr:1: bad header: unexpected token '7'"
  [header_count_overflow.hgr]="header_count_overflow.hgr:1: bad header: |V| = 3000000000 exceeds"
  [empty_file.hgr]="empty_file.hgr: bad header: the file is empty"
  [only_comments.hgr]="only_comments.hgr: bad header: no header line"
  [unknown_fmt.hgr]="unknown_fmt.hgr:1: bad header: unknown fmt '2'"
  [unknown_fmt_non_integer.hgr]="unknown_fmt_non_integer.hgr:1: bad header: unknown fmt 'x1'"
  [negative_vertex_weight.hgr]="negative_vertex_weight.hgr:4: negative vertex weight -2"
  [negative_net_weight.hgr]="negative_net_weight.hgr:3: negative net weight -5"
  [non_integer_weight.hgr]="non_integer_weight.hgr:4: vertex weight '2.5' is not an integer"
  [non_integer_net_weight.hgr]="non_integer_net_weight.hgr:2: net weight 'abc' is not an integer"
  [too_few_nets.hgr]="too_few_nets.hgr:4: too few net lines"
  [too_few_vertex_weights.hgr]="too_few_vertex_weights.hgr:5: too few vertex weight lines"
  [missing_vertex_weight.hgr]="missing_vertex_weight.hgr:4: missing weight of vertex 2"
  [vertex_weight_extra_token.hgr]="vertex_weight_extra_token.hgr:3: unexpected token '1'"
  [overflow_weight.hgr]="overflow_weight.hgr:4: vertex weight '99999999999999999999' does not fit in 64 bits (integer overflow)"
  [overflow_total_vertex_weight.hgr]="overflow_total_vertex_weight.hgr:4: total vertex weight overflows"
  [overflow_total_net_weight.hgr]="overflow_total_net_weight.hgr:3: total net weight overflows"
  [crlf_pin_out_of_range.hgr]="crlf_pin_out_of_range.hgr:3: pin 3 > |V| = 2"
)

malformed=0
for file in "$data"/*.hgr; do
  name=$(basename "$file")
  is_valid_fixture "$name" && continue
  malformed=$((malformed + 1))
  if [ -n "${expected[$name]+x}" ]; then
    expect_error "malformed $name is rejected with its line" "$data/${expected[$name]}" "$file" -k 2
  else
    # A new fixture without an entry above still has to be rejected and named.
    expect_error "malformed $name is rejected" "$file" "$file" -k 2
  fi
done
missing_fixtures=""
for name in "${!expected[@]}"; do [ -f "$data/$name" ] || missing_fixtures="$missing_fixtures $name"; done
[ -z "$missing_fixtures" ] && pass "every expected malformed fixture exists ($malformed)" ||
  fail "every expected malformed fixture exists" "missing:$missing_fixtures"

# ---------------------------------------------------------------------------------------------
# Fixed-vertex files
# ---------------------------------------------------------------------------------------------

seven=$data/comment_between_nets.hgr  # 7 vertices, unit weights
expect_error "a too short fix file exits 2 with its line" "fix_too_short.fix:7: too few lines" "$seven" -k 4 -f "$data/fix_too_short.fix"
expect_error "a too long fix file exits 2 with its line" "fix_too_long.fix:8: too many lines" "$seven" -k 4 -f "$data/fix_too_long.fix"
expect_error "a fixed part >= k exits 2 with its line" "fix_part_too_large.fix:4: part 4 >= k = 4" "$seven" -k 4 -f "$data/fix_part_too_large.fix"
expect_error "a fixed part valid for k = 4 is >= k for k = 3" "fix_valid.fix:4: part 3 >= k = 3" "$seven" -k 3 -f "$data/fix_valid.fix"
expect_error "a fixed part < -1 exits 2 with its line" "fix_part_below_minus_one.fix:2: part -2 < -1" "$seven" -k 4 -f "$data/fix_part_below_minus_one.fix"
expect_error "a non-integer fixed part exits 2 with its line" "fix_non_integer.fix:5: part 'one' is not an integer" "$seven" -k 4 -f "$data/fix_non_integer.fix"
expect_error "a missing fix file exits 2" "no_such.fix: cannot open file" "$seven" -k 4 -f "$data/no_such.fix"

# ---------------------------------------------------------------------------------------------
# Runs that need a working partitioner
# ---------------------------------------------------------------------------------------------

run "$seven" -k 2 --json
if [ "$rc" -ne 0 ]; then
  fail "--json run exits 0" "exit $rc: $(head -n1 <<<"$err")"
elif ! is_one_json_object "$out"; then
  fail "--json prints exactly one JSON object" "stdout: $(head -c 200 <<<"$out")"
elif ! missing=$(json_keys_present "$out"); then
  fail "--json has every documented key" "missing \"$missing\""
else
  pass "--json prints exactly one JSON object with every documented key"
fi

run "$seven" -k 2
[ "$rc" -eq 0 ] && grep -q 'km1' <<<"$out" && pass "the human summary names km1" ||
  fail "the human summary names km1" "exit $rc, stdout: $(head -n1 <<<"$out")"

run "$seven" -k 4 -f "$data/fix_valid.fix" --partition-file "$tmp/fixed.part"
if [ "$rc" -ne 0 ]; then
  fail "a valid fix file is honoured" "exit $rc: $(head -n1 <<<"$err")"
elif [ "$(sed -n '2p;4p;7p' "$tmp/fixed.part" | tr '\n' ' ')" != "0 3 1 " ]; then
  fail "a valid fix file is honoured" "vertices 2, 4, 7 in parts $(sed -n '2p;4p;7p' "$tmp/fixed.part" | tr '\n' ' ')"
else
  pass "a valid fix file is honoured"
fi
check_partition_file "--partition-file writes |V| lines of parts in [0, k)" "$tmp/fixed.part" 7 4

# The same weights with these fixed vertices admit no part weight <= 10 = (1 + 0.03) * ceil(39 / 4).
run "$data/crlf_line_endings.hgr" -k 4 -f "$data/fix_valid.fix" --partition-file "$tmp/infeasible.part"
if [ "$rc" -ne 3 ]; then
  fail "an infeasible instance exits 3" "exit $rc: $(head -n1 <<<"$err")"
elif ! grep -q 'infeasible' <<<"$err"; then
  fail "an infeasible instance exits 3 and says why" "stderr: $(head -n1 <<<"$err")"
else
  pass "an infeasible instance exits 3 and says why"
fi
check_partition_file "an infeasible partition is still written" "$tmp/infeasible.part" 7 4

for name in crlf_line_endings.hgr no_final_newline.hgr tabs_and_trailing_spaces.hgr two_digit_fmt.hgr zero_weights.hgr \
  single_pin_nets.hgr; do
  expect_partition "valid $name partitions" "$data/$name" -k 2
done
run "$data/duplicate_pins.hgr" -k 2
[ "$rc" -eq 0 ] && grep -q '^hgpart: warning: .*removed 2 duplicate pins' <<<"$err" &&
  pass "duplicate pins are a warning on stderr" || fail "duplicate pins are a warning on stderr" "exit $rc: $err"
run "$data/trailing_content.hgr" -k 2 --json
[ "$rc" -eq 0 ] && grep -q 'ignored 1 line' <<<"$out" && is_one_json_object "$out" &&
  pass "warnings appear in the JSON warnings array" || fail "warnings appear in the JSON warnings array" "exit $rc: $out"

run "$seven" -k 3 --seed 7 --partition-file "$tmp/a.part"
run "$seven" -k 3 --seed 7 --partition-file "$tmp/b.part"
cmp -s "$tmp/a.part" "$tmp/b.part" && pass "the same seed gives the same partition" ||
  fail "the same seed gives the same partition" "a.part and b.part differ"

expect_error "an unwritable output path exits 2" "cannot write" "$seven" -k 2 --partition-file "$tmp/no_such_dir/out.part"

run --demo
[ "$rc" -eq 0 ] && grep -q 'km1' <<<"$out" && pass "--demo exits 0 and prints a summary" ||
  fail "--demo exits 0 and prints a summary" "exit $rc: $(head -n1 <<<"$err")"
run --demo -k 4 --json
if [ "$rc" -eq 0 ] && is_one_json_object "$out" && grep -q '"fixed_vertices": 4' <<<"$out"; then
  pass "--demo --json reports its k fixed processors"
else
  fail "--demo --json reports its k fixed processors" "exit $rc: $(head -c 200 <<<"$out")"
fi

# ---------------------------------------------------------------------------------------------
# KaHyPar-style command line: -h FILE, -o km1|cut, -m, -t, -w, --preset-type, --version
# ---------------------------------------------------------------------------------------------

run -h "$seven" -k 2
[ "$rc" -eq 0 ] && grep -q '^km1 ' <<<"$out" && grep -q '^cut ' <<<"$out" &&
  pass "-h FILE -k 2 partitions and prints km1 and cut" || fail "-h FILE -k 2 partitions and prints km1 and cut" "exit $rc: $(head -n1 <<<"$err")"
expect_partition "--hypergraph=FILE partitions" --hypergraph="$seven" -k 2
expect_error "-h without a file is a usage error that says what -h is now" "--help prints the help" -h
expect_error "-h followed by another flag is a usage error" "-h takes the hypergraph file" -h -k 2
expect_error "-h FILE and a positional FILE are a usage error" "the input is given twice" -h "$seven" "$seven" -k 2

run --version
[ "$rc" -eq 0 ] && grep -qE '^hgpart [0-9]+\.[0-9]+(\.[0-9]+)?$' <<<"$out" && pass "--version prints 'hgpart X.Y.Z' and exits 0" ||
  fail "--version prints 'hgpart X.Y.Z' and exits 0" "exit $rc, stdout: $out"

expect_error "-o bogus is a usage error" "unknown objective 'bogus'" "$seven" -k 2 -o bogus
expect_error "-o OUT.part (the old output flag) is a usage error pointing to --partition-file" "use --partition-file PATH" \
  "$seven" -k 2 -o "$tmp/old.part"
[ ! -e "$tmp/old.part" ] && pass "-o OUT.part writes no file" || fail "-o OUT.part writes no file" "$tmp/old.part exists"
run "$seven" -k 3 --json
grep -q '"objective": "km1"' <<<"$out" && pass "the default objective is km1" || fail "the default objective is km1" "$out"
run "$seven" -k 3 -o cut --json
[ "$rc" -eq 0 ] && grep -q '"objective": "cut"' <<<"$out" && pass "-o cut is reported as the objective" ||
  fail "-o cut is reported as the objective" "exit $rc: $out"
expect_partition "--objective=km1 partitions" "$seven" -k 3 --objective=km1

expect_error "-m bogus is a usage error" "unknown mode 'bogus'" "$seven" -k 2 -m bogus
expect_partition "-m recursive partitions" "$seven" -k 3 -m recursive
run "$seven" -k 3 -m direct --json
[ "$rc" -eq 0 ] && grep -q '"mode": "direct"' <<<"$out" && pass "-m direct partitions and is reported" ||
  fail "-m direct partitions and is reported" "exit $rc: $out"

expect_partition "--preset-type quality is accepted" "$seven" -k 3 --preset-type quality
expect_partition "--preset-type=fast is accepted" "$seven" -k 3 --preset-type=fast
expect_partition "--preset quality (the old spelling) is still accepted" "$seven" -k 3 --preset quality
expect_error "--preset and --preset-type together are a flag given twice" "given twice" "$seven" -k 3 --preset fast --preset-type quality
expect_error "an unknown --preset-type is a usage error" "unknown preset 'strong'" "$seven" -k 3 --preset-type strong
expect_partition "--fix, --fixed and -f are the same flag" "$seven" -k 4 --fixed "$data/fix_valid.fix"
expect_error "-t 0 is a usage error" "N must be in [1, 1024]" "$seven" -k 2 -t 0

# -w: KaHyPar's file name next to the input, ending in .hgpart; EPS as written on the command line.
mkdir -p "$tmp/w"
cp "$seven" "$tmp/w/in.hgr"
run -h "$tmp/w/in.hgr" -k 3 -e 0.10 --seed 4 -w --partition-file "$tmp/w_copy.part"
named="$tmp/w/in.hgr.part3.epsilon0.10.seed4.hgpart"
if [ "$rc" -ne 0 ]; then
  fail "-w writes FILE.part<K>.epsilon<EPS>.seed<S>.hgpart next to the input" "exit $rc: $(head -n1 <<<"$err")"
else
  check_partition_file "-w writes FILE.part<K>.epsilon<EPS>.seed<S>.hgpart next to the input with |V| lines" "$named" 7 3
  grep -qF "written    $named" <<<"$out" && pass "the summary names the file -w wrote" || fail "the summary names the file -w wrote" "$out"
  cmp -s "$named" "$tmp/w_copy.part" && pass "-w and --partition-file write the same partition" ||
    fail "-w and --partition-file write the same partition" "files differ"
fi
run -h "$tmp/w/in.hgr" -k 2 -e 0.03 -o km1 -m direct --seed 1 -t 2 --preset-type default -w 1 --json
[ "$rc" -eq 0 ] && [ -f "$tmp/w/in.hgr.part2.epsilon0.03.seed1.hgpart" ] && grep -q 'part2.epsilon0.03.seed1.hgpart' <<<"$out" &&
  pass "a KaHyPar command line (-h -k -e -o -m --seed -t --preset-type -w 1) runs and writes its file" ||
  fail "a KaHyPar command line (-h -k -e -o -m --seed -t --preset-type -w 1) runs and writes its file" "exit $rc: $(head -n1 <<<"$err")"
run -h "$tmp/w/in.hgr" -k 4 --write-partition-file=true
[ "$rc" -eq 0 ] && [ -f "$tmp/w/in.hgr.part4.epsilon0.03.seed1.hgpart" ] && pass "--write-partition-file=true (Mt-KaHyPar's spelling) works like -w" ||
  fail "--write-partition-file=true (Mt-KaHyPar's spelling) works like -w" "exit $rc: $(head -n1 <<<"$err")"
run -h "$tmp/w/in.hgr" -k 5 -w false
[ "$rc" -eq 0 ] && [ ! -e "$tmp/w/in.hgr.part5.epsilon0.03.seed1.hgpart" ] && pass "-w false writes nothing" ||
  fail "-w false writes nothing" "exit $rc, $(ls "$tmp/w")"
expect_error "-w maybe is a usage error" "takes true, false, 1 or 0" -h "$tmp/w/in.hgr" -k 2 --write-partition=maybe
expect_error "-w with --demo is a usage error" "-w writes next to the input file" --demo -w

# ---------------------------------------------------------------------------------------------
# Shared instances
# ---------------------------------------------------------------------------------------------

if [ ! -d "$shared" ]; then
  echo "skip  shared instances: $shared not found"
else
  expect_error "corrupted_hypergraph_with_empty_hyperedges.hgr names line 3" \
    "corrupted_hypergraph_with_empty_hyperedges.hgr:3: empty net" \
    "$shared/corrupted_hypergraph_with_empty_hyperedges.hgr" -k 2
  expect_error "corrupted_hypergraph_with_invalid_pin.hgr names line 3 and pin 11" \
    "corrupted_hypergraph_with_invalid_pin.hgr:3: pin 11 > |V| = 2" \
    "$shared/corrupted_hypergraph_with_invalid_pin.hgr" -k 2

  run "$shared/isolated_hns.hgr" -k 2
  [ "$rc" -eq 0 ] && grep -q '|E| = 3' <<<"$err" && pass "isolated_hns.hgr warns that |E| becomes 3" ||
    fail "isolated_hns.hgr warns that |E| becomes 3" "exit $rc: $err"

  for name in unweighted_hypergraph.hgr hypergraph_with_edge_weights.hgr hypergraph_with_node_weights.hgr \
    hypergraph_with_node_and_edge_weights.hgr twocenters.hgr karate_club.graph.hgr bad_for_ec.hgr \
    star_like_structure.hgr yaim13_example.hgr test_instance.hgr; do
    expect_partition "shared $name partitions into 2 parts" "$shared/$name" -k 2
  done

  run "$shared/ISPD98_ibm01.hgr" -k 4 -f "$shared/ibm01.k4.p1.fix" --partition-file "$tmp/ibm01.part" --json
  if [ "$rc" -ne 0 ]; then
    fail "ibm01 with its fix file" "exit $rc: $(head -n1 <<<"$err")"
  elif ! is_one_json_object "$out" || ! grep -q '"fixed_vertices": 127' <<<"$out"; then
    fail "ibm01 with its fix file reports 127 fixed vertices" "$(head -c 300 <<<"$out")"
  else
    # Every fixed vertex must sit in its part.
    moved=$(paste -d' ' "$shared/ibm01.k4.p1.fix" "$tmp/ibm01.part" | awk '$1 != -1 && $1 != $2' | wc -l)
    [ "$moved" -eq 0 ] && pass "ibm01 with its fix file keeps all 127 fixed vertices" ||
      fail "ibm01 with its fix file keeps all 127 fixed vertices" "$moved moved"
  fi
  check_partition_file "--partition-file on ibm01 writes 12752 lines" "$tmp/ibm01.part" 12752 4
  expect_error "a fix file for another hypergraph exits 2" "ibm01.k4.p1.fix:8: too many lines" \
    "$seven" -k 4 -f "$shared/ibm01.k4.p1.fix"

  # -o cut on ibm01 at k = 4: the reported cut and km1 are those of the written partition.
  run -h "$shared/ISPD98_ibm01.hgr" -k 4 -e 0.03 -o cut --seed 2 --partition-file "$tmp/ibm01.cut.part" --json
  if [ "$rc" -ne 0 ] || ! grep -q '"objective": "cut"' <<<"$out"; then
    fail "-o cut on ibm01 at k = 4 reports objective cut" "exit $rc: $(head -c 300 <<<"$out")"
  else
    read -r cut km1 < <(recount "$shared/ISPD98_ibm01.hgr" "$tmp/ibm01.cut.part")
    [ "$cut" = "$(json_number "$out" cut)" ] && [ "$km1" = "$(json_number "$out" km1)" ] &&
      pass "-o cut on ibm01 at k = 4 reports the cut and km1 recounted from its partition file ($cut, $km1)" ||
      fail "-o cut on ibm01 at k = 4 reports the cut and km1 recounted from its partition file" \
        "recounted cut $cut, km1 $km1; reported $(json_number "$out" cut), $(json_number "$out" km1)"
  fi

  # Threads split the recursion only on big enough halves: ibm01 at k = 8 has them.
  run -h "$shared/ISPD98_ibm01.hgr" -k 8 -o cut -t 1 --partition-file "$tmp/ibm01.t1.part"
  run -h "$shared/ISPD98_ibm01.hgr" -k 8 -o cut -t 2 --partition-file "$tmp/ibm01.t2.part"
  [ "$rc" -eq 0 ] && cmp -s "$tmp/ibm01.t1.part" "$tmp/ibm01.t2.part" && pass "-t 2 gives the same partition as -t 1 (ibm01, k = 8)" ||
    fail "-t 2 gives the same partition as -t 1 (ibm01, k = 8)" "exit $rc or the partitions differ"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]

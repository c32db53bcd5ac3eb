#!/usr/bin/env bash
# Every numeric option of every subcommand, found from its --help, given values that are not
# numbers of its type (issue 10, "Bad input that becomes something else"): each must exit 2 with
# a message naming the option, before any output folder is made. The list is read from the
# program, so an option added later is tested without this file changing. Then the bounds of the
# options whose ranges the command line itself sets, at, inside and outside each bound.
# Usage: cli_options_test.sh MAVOID SCRATCH
set -uo pipefail
mavoid=$(realpath "$1")
root=$2
rm -rf "$root"
mkdir -p "$root"
cd "$root" || exit 1
failures=0
checked=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# refused OPTION VALUE COMMAND...: exit 2, the option named, no output folder.
refused() {
  local option=$1 value=$2
  shift 2
  local err rc
  err=$("$@" "$option" "$value" --out out 2>&1 >/dev/null)
  rc=$?
  checked=$((checked + 1))
  [ "$rc" -eq 2 ] || fail "$* $option '$value': exit $rc, expected 2 ($err)"
  [[ "$err" == *"$option"* ]] || fail "$* $option '$value': the message does not name the option: $err"
  [ ! -e out ] || { fail "$* $option '$value': an output folder was made"; rm -rf out; }
}

for cmd in plan fly campaign; do
  options=$("$mavoid" "$cmd" --help | sed -nE 's/^ +(--[a-z0-9-]+) (FLOAT|UINT|INT)[: =].*/\1 \2/p; s/^ +(--[a-z0-9-]+) (FLOAT|UINT|INT)$/\1 \2/p')
  [ -n "$options" ] || fail "$cmd --help lists no numeric option"
  while read -r option type; do
    bad=("" " " "nan" "NaN" "inf" "-inf" "1e309" "-1e309" "abc" "1,5" "0x")
    case $type in
      UINT) bad+=("-1" "-0.5" "1.5" "1e20" "18446744073709551616") ;;
      INT) bad+=("1.5" "1e20" "9007199254740993e3") ;;
    esac
    for value in "${bad[@]}"; do refused "$option" "$value" "$mavoid" "$cmd"; done
  done <<< "$options"
done

# Bounds the command line sets (the layers' own ranges are tested beside the layers).
quick=(--blocks 3 --max-iterations 3000 --quiet)
accepted() {
  checked=$((checked + 1))
  rm -rf ok
  "$mavoid" "$@" --out ok > /dev/null 2>&1 || fail "$*: refused, but within range"
}
outside() {
  checked=$((checked + 1))
  local err
  err=$("$mavoid" "$@" --out out 2>&1 >/dev/null)
  [ $? -eq 2 ] || fail "$*: accepted, but out of range"
  [[ "$err" == *"range"* ]] || fail "$*: the message gives no range: $err"
  rm -rf out
}
outside plan "${quick[@]}" --time-limit 0
accepted plan "${quick[@]}" --time-limit 1e-3
accepted plan "${quick[@]}" --time-limit 1e6
outside plan "${quick[@]}" --time-limit 1.000001e6
outside plan "${quick[@]}" --time-limit 1e10
outside plan --blocks 3 --quiet --max-iterations 10000001
accepted plan --blocks 3 --quiet --max-iterations 1e7
outside plan "${quick[@]}" --max-turn 0
accepted plan "${quick[@]}" --max-turn 90
outside plan "${quick[@]}" --max-climb -1
fly=(fly --model guidance --blocks 3 --max-iterations 3000 --quiet)
outside "${fly[@]}" --max-time 0
accepted "${fly[@]}" --max-time 1e-3
outside "${fly[@]}" --max-time 1000001
outside "${fly[@]}" --telemetry-rate 0.01
accepted "${fly[@]}" --telemetry-rate 0.0167
accepted "${fly[@]}" --telemetry-rate 1000
outside "${fly[@]}" --telemetry-rate 1000.5
outside "${fly[@]}" --airspeed 0
outside "${fly[@]}" --airspeed 60.1

# Accepted means used as given: the value reaches path.json unchanged.
rm -rf ok
"$mavoid" plan "${quick[@]}" --seed 1e3 --max-climb 0 --mode constant-climb --out ok > /dev/null 2>&1 || fail "--seed 1e3"
grep -q '"seed": 1000' ok/path.json || fail "--seed 1e3 did not reach path.json as 1000"
grep -q '"max_climb_rad": 0.0' ok/path.json || fail "--max-climb 0 did not reach path.json as 0"
checked=$((checked + 2))
# Whole numbers are exact 64-bit integers (a double would round 2^53 + 1), and a number next to 0
# is a number, not an error.
rm -rf ok
"$mavoid" plan "${quick[@]}" --seed 9007199254740993 --out ok > /dev/null 2>&1 || fail "--seed 2^53 + 1"
grep -q '"seed": 9007199254740993' ok/path.json || fail "--seed 9007199254740993 did not reach path.json exactly"
rm -rf ok
"$mavoid" plan "${quick[@]}" --seed 18446744073709551615 --out ok > /dev/null 2>&1 || fail "--seed 2^64 - 1"
accepted plan "${quick[@]}" --clearance 1e-320
checked=$((checked + 2))

# Text options that name things: a name given twice, and an empty origin, are refused, each
# naming the option (a repeated condition once counted every flight twice on the picture).
named() {
  checked=$((checked + 1))
  local option=$1 err
  shift
  err=$("$mavoid" "$@" --out out 2>&1 >/dev/null)
  [ $? -eq 2 ] || fail "$*: accepted"
  [[ "$err" == *"$option"* ]] || fail "$*: the message does not name $option: $err"
  [ ! -e out ] || { fail "$*: an output folder was made"; rm -rf out; }
}
named --conditions campaign --placements 1 --ratios 1 --conditions exact,exact --no-progress
named --conditions popup-campaign --cities 1 --conditions replan,oracle,replan --no-progress
named --autopilots city-campaign --cities 1 --autopilots book,book --no-progress
named --origin plan "${quick[@]}" --origin ""
named --origin "${fly[@]}" --origin ""

if [ "$failures" -ne 0 ]; then
  echo "$failures of $checked checks failed" >&2
  exit 1
fi
echo "numeric options: $checked checks passed"

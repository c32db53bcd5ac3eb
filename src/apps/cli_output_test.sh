#!/usr/bin/env bash
# The output folder as a careless user meets it (issue 10, "Data loss"): every case runs the real
# program, checks its exit status and message, and compares a checksummed listing of the whole
# scratch tree before and after, so that a refused run is seen to have changed nothing at all.
# Usage: cli_output_test.sh MAVOID SCRATCH SOURCE_TREE
set -uo pipefail
mavoid=$(realpath "$1")
root=$2
source=$(realpath "$3")
rm -rf "$root"
mkdir -p "$root"
cd "$root" || exit 1
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# Every entry under the scratch tree: type, path, and the bytes' checksum for files.
tree() {
  (cd "$root" && find . -mindepth 1 \( -type f -printf '%y %p ' -exec sha256sum {} \; \) -o \( ! -type f -printf '%y %p\n' \) |
    sed 's/  \..*$//' | sort)
}

# quick_plan ARGS...: a plan that takes a few milliseconds.
quick_plan() { "$mavoid" plan --blocks 3 --max-iterations 3000 --quiet "$@"; }

# refused NAME EXPECTED_MESSAGE_REGEX COMMAND...: exit 2, the message, and nothing changed.
refused() {
  local name=$1 pattern=$2
  shift 2
  local before after err rc
  before=$(tree)
  err=$("$@" 2>&1 >/dev/null)
  rc=$?
  after=$(tree)
  [ "$rc" -eq 2 ] || fail "$name: exit $rc, expected 2 ($err)"
  [[ "$err" =~ $pattern ]] || fail "$name: message '$err' does not match '$pattern'"
  [ "$before" == "$after" ] || fail "$name: the tree changed: $(diff <(echo "$before") <(echo "$after") | head -5)"
}

# 1. A folder with a user's own files, a file, a device, the inputs' folder, the current folder.
mkdir precious && echo t > precious/thesis.txt
refused "folder with a user's file" "--out 'precious'.*did not write.*--force" quick_plan --out precious
echo data > plain.txt
refused "a plain file" "is a file" quick_plan --out plain.txt
refused "a device" "special file" quick_plan --out /dev/null --force
[ -c /dev/null ] || fail "/dev/null is no longer a character device"
refused "the root folder" "root folder" quick_plan --out / --force
refused "an empty name" "expected the name of a folder" quick_plan --out ""

quick_plan --out f || fail "plan into f"
cp f/world.json world-copy.json
refused "the folder holding the world and path" "an input of this run" \
  "$mavoid" fly --model guidance --world f/world.json --path f/path.json --out f --quiet --force
mkdir myrun && cp "$source/scenarios/fig10.yaml" myrun/scenario.yaml || fail "no scenarios/fig10.yaml"
refused "the folder holding the scenario" "an input of this run" \
  "$mavoid" fly --model guidance --scenario myrun/scenario.yaml --out myrun --quiet
refused "the current folder as \$PWD" "current folder" quick_plan --out "$PWD"
mkdir -p s3/s4
(cd s3/s4 && refused "../s4 from inside s4" "current folder" quick_plan --out ../s4)
[ -d s3/s4 ] || fail "s3/s4 disappeared"

# --force takes a user's folder, but never its inputs.
quick_plan --out precious --force || fail "--force on a user's folder"
[ -f precious/manifest.json ] && [ ! -e precious/thesis.txt ] || fail "--force did not replace precious"

# 2. A failed rerun leaves the earlier, complete result as it was.
"$mavoid" fly --model guidance --blocks 3 --max-iterations 3000 --out g --quiet || fail "first flight into g"
before=$(cd g && sha256sum ./* | sort)
out=$("$mavoid" fly --model guidance --blocks 3 --max-iterations 3000 --goal 5000,5000,50 --out g 2>&1)
rc=$?
[ "$rc" -eq 1 ] || fail "unreachable goal: exit $rc ($out)"
[[ "$out" =~ "kept the earlier output" ]] || fail "unreachable goal: output '$out' does not say the earlier output was kept"
[ "$before" == "$(cd g && sha256sum ./* | sort)" ] || fail "a failed rerun changed g"
# A rerun that succeeds replaces mavoid's own output, with no warning.
"$mavoid" fly --model guidance --blocks 3 --max-iterations 3000 --seed 2 --out g --quiet || fail "rerun into g"
[ -f g/telemetry.csv ] || fail "the rerun into g left no telemetry"
# A user's file added to an output makes it theirs.
echo mine > g/notes.txt
refused "an output with a user's file in it" "notes.txt" quick_plan --out g

# 3. Trailing slashes, paths through "..", and symlinks.
quick_plan --out newdir/ || fail "--out newdir/"
[ -f newdir/path.json ] || fail "--out newdir/ wrote no newdir/path.json"
(cd s3/s4 && quick_plan --out ../s5) || fail "--out ../s5 from inside s3/s4"
[ -f s3/s5/path.json ] || fail "--out ../s5 wrote no s3/s5/path.json"
ln -s newdir link
quick_plan --out link/ --seed 3 || fail "--out through a symlink"
[ -L link ] || fail "--out through a symlink replaced the link"
grep -q '"seed": 3' newdir/path.json || fail "--out through a symlink did not write into the folder it points to"
ln -s plain.txt link-to-file
refused "a link to a file" "symbolic link to a file" quick_plan --out link-to-file --force

# 4. Interrupted runs: SIGINT and SIGTERM remove the staging folder; after kill -9, the next run
# removes what the killed one left.
for sig in INT TERM KILL; do
  rm -rf long
  # A script's background job starts with SIGINT ignored; a user's Ctrl-C reaches a foreground
  # run with it at its default, as here.
  env --default-signal=INT,TERM "$mavoid" plan --anytime --time-limit 20 --max-iterations 10000000 --quiet --out long &
  pid=$!
  for _ in $(seq 100); do
    compgen -G "long.tmp-*" > /dev/null && break
    sleep 0.05
  done
  compgen -G "long.tmp-*" > /dev/null || fail "$sig: no staging folder appeared"
  kill -s "$sig" "$pid"
  wait "$pid" 2>/dev/null
  rc=$?
  case $sig in
    INT) [ "$rc" -eq 130 ] || fail "SIGINT: exit $rc, expected 130" ;;
    TERM) [ "$rc" -eq 143 ] || fail "SIGTERM: exit $rc, expected 143" ;;
  esac
  if [ "$sig" != KILL ]; then
    compgen -G "long.tmp-*" > /dev/null && fail "$sig left $(echo long.tmp-*)"
  else
    compgen -G "long.tmp-*" > /dev/null || fail "kill -9 left no staging folder (the test proves nothing)"
    quick_plan --out long || fail "the run after kill -9"
    compgen -G "long.tmp-*" > /dev/null && fail "the run after kill -9 left $(echo long.tmp-*)"
  fi
  [ -e long ] && [ "$sig" != KILL ] && fail "$sig: an interrupted first run left a folder 'long'"
done

# A signal the caller set to be ignored (nohup, a script's background job) stays ignored.
rm -rf ignored
bash -c 'trap "" HUP INT; exec "$0" plan --anytime --time-limit 1.5 --max-iterations 10000000 --quiet --out ignored' \
  "$mavoid" &
pid=$!
sleep 0.5
kill -s HUP "$pid" 2>/dev/null
kill -s INT "$pid" 2>/dev/null
wait "$pid"
rc=$?
[ "$rc" -eq 0 ] && [ -f ignored/path.json ] || fail "an ignored SIGHUP/SIGINT ended the run (exit $rc)"

# 5. The campaign is refused before any flight, not after them.
start=$(date +%s)
mkdir precious3 && echo t > precious3/t.txt
refused "campaign into a user's folder" "did not write" "$mavoid" campaign --placements 100000 --out precious3 --quiet
[ $(($(date +%s) - start)) -lt 20 ] || fail "the campaign was refused only after flying"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)" >&2
  exit 1
fi
echo "output folder: every case passed"

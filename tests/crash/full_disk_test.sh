#!/usr/bin/env bash
# Writing into a full file system: a small tmpfs, mounted in a private mount namespace that disappears
# with the test (root, or an unprivileged user namespace where the kernel allows it), holds a run, a
# solution and an evaluation; once the disk is filled, every writer must fail with one clear line and
# exit 1, and leave the earlier files byte for byte as they were, with no temporary behind.
#   full_disk_test.sh GDCBF
set -u
gdcbf=$(realpath "$1")
if [[ "${GDCBF_IN_NAMESPACE:-}" != 1 ]]; then
  namespace=(unshare --mount --propagation private)
  [[ $(id -u) -eq 0 ]] || namespace=(unshare --user --map-root-user --mount --propagation private)
  GDCBF_IN_NAMESPACE=1 exec "${namespace[@]}" bash "$0" "$@"
  echo "FAIL: cannot enter a private mount namespace (${namespace[*]})"
  exit 1
fi

work=$(mktemp -d)
trap 'umount "$work/disk" 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
disk=$work/disk
mkdir -p "$disk"
mount -t tmpfs -o size=4m tmpfs "$disk" || fail "cannot mount a tmpfs on $disk"

"$gdcbf" collect DoubleIntegrator --episodes 10 --seed 1 -o "$work/data.h5" >/dev/null || fail "collect"
train=(train --data "$work/data.h5" -o "$disk/run" --method gdcbf-smooth --hidden 16,16 --batch-size 32
       --checkpoint-every 100 --metrics-every 10 --threads 1)
"$gdcbf" "${train[@]}" --steps 200 >/dev/null || fail "the first training on the tmpfs failed"
"$gdcbf" solve gen:corridor:6 -o "$disk/solution.json" >/dev/null || fail "the first solve failed"
"$gdcbf" eval "$disk/run" --episodes 2 --seeds 1 --json "$disk/eval.json" >/dev/null || fail "the first eval failed"
before=$(cd "$disk" && sha256sum run/* solution.json eval.*)

# Fill the disk to the last page.
dd if=/dev/zero of="$disk/filler" bs=4096 2>/dev/null
[[ $(df --output=avail -B1 "$disk" | tail -1) -eq 0 ]] || fail "the tmpfs is not full: $(df -h "$disk" | tail -1)"

# Each writer: exit 1, one line on stderr that names the file and says why.
expect_full() {
  local what=$1 file=$2
  shift 2
  "$gdcbf" "$@" >"$work/out" 2>"$work/err"
  local code=$?
  [[ $code -eq 1 ]] || fail "$what on a full disk exited $code, not 1: $(cat "$work/err")"
  [[ $(wc -l <"$work/err") -eq 1 ]] || fail "$what on a full disk printed more than one line: $(cat "$work/err")"
  grep -q "$file.*No space left on device" "$work/err" || fail "$what on a full disk did not say which file and why: $(cat "$work/err")"
  echo "ok: $what: $(cat "$work/err")"
}
expect_full "resuming training" "$disk/run/" "${train[@]}" --steps 400 --resume
expect_full "a fresh training run" "$disk/run2/" "${train[@]/$disk\/run/$disk/run2}" --steps 200
expect_full "solve --out" "$disk/solution.json" solve gen:corridor:7 -o "$disk/solution.json"
expect_full "eval --json" "$disk/eval." eval "$disk/run" --episodes 3 --seeds 2 --json "$disk/eval.json"
expect_full "collect -o" "$disk/more.h5" collect DoubleIntegrator --episodes 10 --seed 2 -o "$disk/more.h5"

after=$(cd "$disk" && sha256sum run/* solution.json eval.*)
[[ "$before" == "$after" ]] || fail "files changed on a full disk: $(diff <(echo "$before") <(echo "$after"))"
echo "ok: the run, the solution and the evaluation are byte for byte as before"
left=$(find "$disk" -name '*.tmp.*')
[[ -z "$left" ]] || fail "temporaries left behind: $left"
[[ ! -e "$disk/more.h5" ]] || fail "collect left a partial dataset"
echo "ok: no temporary and no partial file left"

# A disk that fills up while training: the metrics rows still fit, the next checkpoint does not.
rm "$disk/filler"
checkpoint=$(sha256sum <"$disk/run/checkpoint.h5")
free=$(df --output=avail -B1 "$disk" | tail -1)
fallocate -l $((free - 24 * 4096)) "$disk/filler" || fail "cannot fill the tmpfs"
"$gdcbf" "${train[@]}" --steps 400 --resume >"$work/out" 2>"$work/err"
code=$?
[[ $code -eq 1 && $(wc -l <"$work/err") -eq 1 ]] || fail "a checkpoint on a disk that fills up: exit $code, $(cat "$work/err")"
grep -q "$disk/run/checkpoint.h5: cannot write.*No space left on device" "$work/err" || fail "the failed checkpoint was not named with its reason: $(cat "$work/err")"
[[ $(sha256sum <"$disk/run/checkpoint.h5") == "$checkpoint" ]] || fail "the failed checkpoint write changed the previous checkpoint"
[[ -z $(find "$disk" -name '*.tmp.*') ]] || fail "the failed checkpoint left its temporary: $(find "$disk" -name '*.tmp.*')"
echo "ok: a checkpoint on a disk that fills up: $(cat "$work/err")"

# With space again, the run resumes from the checkpoint the full disk left intact.
rm "$disk/filler"
"$gdcbf" "${train[@]}" --steps 400 --resume >"$work/out" 2>&1 || fail "resuming after freeing space failed: $(cat "$work/out")"
grep -q "resumed from step 200" "$work/out" || fail "did not resume from step 200: $(cat "$work/out")"
echo "ok: resumes from the intact checkpoint once there is space"
echo "full-disk checks passed"

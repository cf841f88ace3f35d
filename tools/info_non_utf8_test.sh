#!/usr/bin/env bash
# mocap info on a C3D whose point label holds a byte that is not UTF-8 (labels are raw bytes in C3D): the
# summary prints, with U+FFFD for the bad byte, instead of failing on the JSON encoding.
# Usage: info_non_utf8_test.sh MOCAP DATA_DIR SCRATCH_DIR ($MOCAP_TEST_DATA overrides DATA_DIR). Exits 77
# (skipped) when the real data is absent.
set -u
mocap=$1 data=${MOCAP_TEST_DATA:-$2} dir=$3
c3d=$data/c3d/c3dorg-sample01/Eb015pi.c3d
if [[ ! -f $c3d ]]; then echo "real test data not found under $data"; exit 77; fi
rm -rf "$dir" && mkdir -p "$dir"
cp "$c3d" "$dir/label.c3d" && chmod u+w "$dir/label.c3d"
offset=$(grep -boa "RFT1" "$dir/label.c3d" | head -1 | cut -d: -f1)
if [[ -z $offset ]]; then echo "FAIL: label RFT1 not found in $c3d"; exit 1; fi
printf '\xff' | dd of="$dir/label.c3d" bs=1 seek="$offset" conv=notrunc status=none
status=0
for mode in --json ""; do
  output=$("$mocap" info $mode "$dir/label.c3d" 2>&1)
  code=$?
  if [[ $code != 0 ]]; then
    echo "FAIL: mocap info $mode exited $code: $output"
    status=1
  elif ! grep -q $'\xef\xbf\xbdFT1' <<<"$output"; then
    echo "FAIL: mocap info $mode does not show the label as U+FFFD FT1"
    status=1
  else
    echo "ok: mocap info $mode"
  fi
done
exit $status

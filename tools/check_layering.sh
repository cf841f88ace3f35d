#!/usr/bin/env bash
# Fails when a stage includes a sibling stage, sim includes a stage, or core includes anything above it.
# Usage: tools/check_layering.sh [ROOT]
set -u
root=${1:-$(dirname "$0")/..}
cd "$root" || exit 2
stages=(calib reconstruct ik similarity)
status=0
check() {  # folder, regex of forbidden include roots
  local hits
  hits=$(grep -rnE "#include \"($2)/" "$1" 2>/dev/null)
  if [[ -n $hits ]]; then
    echo "layering: $1 must not include $2:"; echo "$hits"; status=1
  fi
}
for s in "${stages[@]}"; do
  check "$s" "$(printf '%s\n' "${stages[@]}" sim apps bench | grep -vx "$s" | paste -sd'|')"
done
check sim "calib|reconstruct|ik|similarity|apps|bench"
check core "calib|reconstruct|ik|similarity|sim|apps|bench"
((status == 0)) && echo "layering: ok"
exit $status

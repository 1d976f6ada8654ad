#!/usr/bin/env bash
# scripts/check_folder_graph.sh [ROOT] — prints which library folders each folder includes
# (include/ringpatch/X and src/X together, `#include "ringpatch/Y/..."`) and fails on an edge that
# goes against the order of the step below: a folder includes only earlier ones, so no cycle.
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}

order=(core config parallel scene integrate gravity collide aggregate io analysis run)
# Known backward edges "from->to", tolerated until they are removed (none today).
allowed=()

declare -A rank
for i in "${!order[@]}"; do rank[${order[$i]}]=$i; done
status=0
fail() {
  echo "FAIL: $*"
  status=1
}

# Every folder on disk must have its place in the order.
for dir in "$root"/include/ringpatch/*/ "$root"/src/*/; do
  folder=$(basename "$dir")
  [ -n "${rank[$folder]+x}" ] || fail "folder $folder is not in the order (${order[*]})"
done

for folder in "${order[@]}"; do
  dirs=()
  for dir in "$root/include/ringpatch/$folder" "$root/src/$folder"; do
    [ -d "$dir" ] && dirs+=("$dir")
  done
  [ ${#dirs[@]} -gt 0 ] || continue
  # "count target" per included folder other than itself.
  edges=$(grep -rhoE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"ringpatch/[^/"]+/' "${dirs[@]}" |
    sed -E 's|.*"ringpatch/([^/"]+)/|\1|' | grep -vx "$folder" | sort | uniq -c || true)
  echo "$folder ->" $(echo "$edges" | awk 'NF == 2 { print $2 "(" $1 ")" }')
  while read -r count target; do
    [ -n "$target" ] || continue
    if [ -z "${rank[$target]+x}" ]; then
      fail "$folder includes $target, a folder not in the order"
    elif [ "${rank[$target]}" -gt "${rank[$folder]}" ]; then
      if [[ " ${allowed[*]} " == *" $folder->$target "* ]]; then
        echo "  known backward edge $folder -> $target (allowed)"
      else
        fail "$folder includes $target, which comes later in the order (${order[*]}):"
        grep -rlE "^[[:space:]]*#[[:space:]]*include[[:space:]]*\"ringpatch/$target/" "${dirs[@]}" |
          sed "s|^$root/|  |"
      fi
    fi
  done <<< "$edges"
done

# An allowed edge that no longer exists should leave the list (it would let the edge come back).
for edge in "${allowed[@]}"; do
  from=${edge%->*} to=${edge#*->}
  grep -rqE "^[[:space:]]*#[[:space:]]*include[[:space:]]*\"ringpatch/$to/" \
    "$root/include/ringpatch/$from" "$root/src/$from" 2> /dev/null ||
    echo "note: the allowed edge $edge is gone; remove it from 'allowed' in $0"
done

if [ "$status" = 0 ]; then echo "folder graph: every edge goes earlier in the order"; fi
exit "$status"

#!/bin/bash
# Compares two builds of bench/step (issue 6, docs/performance.md) on a shared host whose speed
# changes from minute to minute: in each round both run at the same time, each pinned to one core
# with one thread (the cores swapped from round to round), so that a slow phase of the host falls
# on both. Prints each round's ms per step and contact ms per step, then their medians.
#
#   bench/compare_builds.sh OLD/bench/step NEW/bench/step [ROUNDS] [bench/step options ...]
#   bench/compare_builds.sh /tmp/old/bench/step build/release/bench/step 6 --presets=mini \
#       --cache=runs/cache05s --set=protocol.normal_load=20e3 --set=time.composite_from=shear --steps=1000
#
# Options after ROUNDS go to both programs (default: --presets=mini --steps=1000); --threads and
# --rounds are set here. Needs two cores, taskset (util-linux) and /usr/bin/python3.
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
old=$1
new=$2
rounds=${3:-6}
shift $(($# < 3 ? $# : 3))
options=("$@")
[ ${#options[@]} -eq 0 ] && options=(--presets=mini --steps=1000)
for program in "$old" "$new"; do
  [ -x "$program" ] || { echo "compare_builds: $program is not an executable" >&2; exit 2; }
done
if ! [[ $rounds =~ ^[1-9][0-9]*$ ]]; then
  echo "compare_builds: ROUNDS = '$rounds': must be a whole number >= 1" >&2
  exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# ms per step of the first timed preset and its contact phase, from one bench/step output.
parse() {
  /usr/bin/python3 - "$1" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
if 'medians' not in text or 'phase breakdown' not in text:
    sys.exit('compare_builds: no timing in the output of bench/step:\n' + text[-2000:])
total = re.search(r'threads: ([0-9.]+) ms/step \(', text.split('medians', 1)[1]).group(1)
row = text.split('phase breakdown', 1)[1].splitlines()[2]
phases = re.findall(r'([0-9.]+) \(\s*[0-9.]+%\)', row)
print(total, phases[3])  # zero forces, 3-node, composite, contact, ...
PY
}

printf '%-6s %-14s %-14s %-14s %-14s\n' round "old ms/step" "new ms/step" "old contact" "new contact"
for ((r = 1; r <= rounds; ++r)); do
  if ((r % 2)); then core_old=0 core_new=1; else core_old=1 core_new=0; fi
  OMP_NUM_THREADS=1 taskset -c $core_old "$old" "${options[@]}" --threads=1 --rounds=3 > "$work/old" 2>&1 &
  pid_old=$!
  OMP_NUM_THREADS=1 taskset -c $core_new "$new" "${options[@]}" --threads=1 --rounds=3 > "$work/new" 2>&1 &
  pid_new=$!
  wait $pid_old || { echo "compare_builds: $old failed:" >&2; tail -20 "$work/old" >&2; exit 1; }
  wait $pid_new || { echo "compare_builds: $new failed:" >&2; tail -20 "$work/new" >&2; exit 1; }
  read -r old_total old_contact < <(parse "$work/old")
  read -r new_total new_contact < <(parse "$work/new")
  printf '%-6s %-14s %-14s %-14s %-14s\n' "$r" "$old_total" "$new_total" "$old_contact" "$new_contact"
  echo "$old_total $new_total $old_contact $new_contact" >> "$work/rows"
done
/usr/bin/python3 - "$work/rows" <<'PY'
import statistics, sys
rows = [list(map(float, line.split())) for line in open(sys.argv[1])]
old, new, old_c, new_c = (statistics.median(col) for col in zip(*rows))
ratios = [n / o for o, n, *_ in rows]
print(f'medians: old {old:.3f} ms/step, new {new:.3f} ms/step (contact {old_c:.4f} -> {new_c:.4f}); '
      f'new/old in the same round: median {statistics.median(ratios):.3f} '
      f'({min(ratios):.3f} to {max(ratios):.3f})')
PY

#!/usr/bin/env bash
# A fuzzing campaign over every target of fuzz/: explore with the fast build, keep what is new,
# check it under ASan, and report (docs/robustness.md, "The campaign").
#
#   1. builds the exploration fuzzers (preset fuzz-explore: libFuzzer at -O2, no sanitizer);
#   2. runs each target from a scratch corpus seeded with fuzz/corpus/<target>/, for a time
#      budget with -fork=N (a finding is kept and the run goes on) or an execution budget in one
#      process;
#   3. merges the inputs that add coverage into fuzz/corpus/<target>/ (-merge=1 on edges only,
#      -use_counters=0: hit counts would keep hundreds of near-copies; files named by their
#      SHA-1), at most --max-kb of them per target (the smallest first), unless --no-merge;
#   4. replays the grown corpus with the asan preset's fuzz_replay_<target> (ASan + UBSan, the
#      allocation counters live: the exploration build has no allocator hooks);
#   5. writes a markdown table (executions, exec/s, coverage, features, corpus size, findings,
#      replay) to the summary file and stdout.
#
# Usage: fuzz/campaign.sh [options] [target...]        (default: every fuzz/<target>.cpp)
#   -j N              jobs per target (default 2)
#   -t SECONDS        time budget per target (default 60), or
#   -r RUNS           execution budget per target (one job only: libFuzzer's -runs)
#   --time-for T=S    a per-target time budget overriding -t (repeatable)
#   --work DIR        scratch directory (default build/fuzz-campaign)
#   --summary FILE    the markdown table (default <work>/summary.md)
#   --max-kb K        cap on the merged additions per target (default 200: CI replays them)
#   --no-merge        leave fuzz/corpus/ alone
#   --no-build        use the existing builds
#   --no-replay       skip the ASan replay
# Findings (crash-*, timeout-*, oom-* inputs) stay in <work>/findings/<target>/; analyse them with
# AMPC_FUZZ_VERBOSE=1 build/asan/fuzz/fuzz_replay_<target> <input>.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=2
seconds=60
runs=""
work="$root/build/fuzz-campaign"
summary=""
merge=1
max_kb=200
build=1
replay=1
declare -A time_for=()
targets=()
while (($#)); do
  case "$1" in
    -j) jobs=$2; shift 2 ;;
    -t) seconds=$2; shift 2 ;;
    -r) runs=$2; shift 2 ;;
    --time-for) time_for[${2%%=*}]=${2#*=}; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --summary) summary=$2; shift 2 ;;
    --max-kb) max_kb=$2; shift 2 ;;
    --no-merge) merge=0; shift ;;
    --no-build) build=0; shift ;;
    --no-replay) replay=0; shift ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 0 ;;
    -*) echo "campaign: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [[ -n $runs && $jobs -gt 1 ]]; then
  echo "campaign: -r counts executions of one process; use -t with -j > 1" >&2
  exit 2
fi
if ((${#targets[@]} == 0)); then
  for source in "$root"/fuzz/*.cpp; do
    name=$(basename "$source" .cpp)
    [[ $name == replay_main ]] || targets+=("$name")
  done
fi
summary=${summary:-$work/summary.md}
explore="$root/build/fuzz-explore"
asan="$root/build/asan"
mkdir -p "$work"

if ((build)); then
  cmake --preset fuzz-explore -S "$root" >"$work/configure-explore.log"
  cmake --build "$explore" -j1 --target "${targets[@]/#/fuzz_}" >"$work/build-explore.log"
  if ((replay)); then
    cmake --preset asan -S "$root" >"$work/configure-asan.log"
    cmake --build "$asan" -j1 --target "${targets[@]/#/fuzz_replay_}" >"$work/build-asan.log"
  fi
fi

# The last status line of a libFuzzer log, "#<execs> <event> cov: C ft: F corp: N/… exec/s: E".
field() { grep -oE "$1: [0-9]+" <<<"$2" | tail -1 | grep -oE '[0-9]+$' || echo 0; }

rows=()
for target in "${targets[@]}"; do
  fuzzer="$explore/fuzz/fuzz_$target"
  seeds="$root/fuzz/corpus/$target"
  corpus="$work/corpus/$target"
  findings="$work/findings/$target"
  log="$work/$target.log"
  rm -rf "$corpus" "$findings"
  mkdir -p "$corpus" "$findings"
  budget=(-max_total_time="${time_for[$target]:-$seconds}")
  [[ -n $runs ]] && budget=(-runs="$runs")
  # Fork mode (also for one job): a finding is saved and the search goes on. An execution
  # budget needs one plain process (-runs), which stops at the first finding.
  parallel=(-fork="$jobs" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  [[ -n $runs ]] && parallel=()
  seeds_before=$(find "$seeds" -type f | wc -l)
  echo "campaign: $target (${budget[*]}, $jobs job(s))" >&2
  start=$(date +%s)
  # libFuzzer exits non-zero on a finding; the campaign records it and goes on.
  "$fuzzer" "${budget[@]}" "${parallel[@]}" -print_final_stats=1 -timeout=10 \
    -artifact_prefix="$findings/" "$corpus" "$seeds" >"$log" 2>&1 || true
  elapsed=$(($(date +%s) - start))
  status_line=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  executions=$(grep -oE '^#[0-9]+' <<<"$status_line" | tr -d '#' || echo 0)
  stat_runs=$(grep -oE 'stat::number_of_executed_units: [0-9]+' "$log" | grep -oE '[0-9]+$' || true)
  [[ -n $stat_runs ]] && executions=$stat_runs
  rate=$((executions / (elapsed > 0 ? elapsed : 1)))
  coverage=$(field cov "$status_line")
  features=$(field ft "$status_line")
  found=$(find "$findings" -type f | wc -l)
  added=0
  if ((merge)); then
    before_list="$work/$target-before.txt"
    find "$seeds" -type f | sort >"$before_list"
    "$fuzzer" -merge=1 -use_counters=0 -artifact_prefix="$findings/" "$seeds" "$corpus" \
      >"$work/$target-merge.log" 2>&1
    # Keep the smallest additions within the cap; the largest go first.
    mapfile -t new_files < <(find "$seeds" -type f | sort | comm -13 "$before_list" -)
    if ((${#new_files[@]} > 0)); then
      while IFS= read -r path; do
        (($(stat -c %s "${new_files[@]}" | awk '{s += $1} END {print int(s / 1024)}') <= max_kb)) &&
          break
        rm -f "$path"
        mapfile -t new_files < <(find "$seeds" -type f | sort | comm -13 "$before_list" -)
      done < <(ls -S "${new_files[@]}")
    fi
    added=$(($(find "$seeds" -type f | wc -l) - seeds_before))
  fi
  replayed="—"
  if ((replay)); then
    replay_start=$(date +%s)
    if "$asan/fuzz/fuzz_replay_$target" "$seeds" >"$work/$target-replay.log" 2>&1; then
      replayed="clean ($(($(date +%s) - replay_start)) s)"
    else
      replayed="**FAILED** (see $target-replay.log)"
    fi
  fi
  rows+=("| \`fuzz_$target\` | $executions | $elapsed | $rate | $coverage | $features |\
 $seeds_before + $added | $found | $replayed |")
done

{
  echo "Campaign of $(date -u '+%Y-%m-%d %H:%M UTC'), $jobs job(s) per target, build fuzz-explore."
  echo
  echo "| target | executions | seconds | exec/s | cov | ft | corpus (seeds + merged) | findings | ASan replay |"
  echo "|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
} | tee "$summary"

#!/usr/bin/env bash
# Issue 20's benchmarks (items 5 and 6), one after the other, then one table of every target:
# figure, target, met or not met, and the load average when it was taken.
#
#     benchmarks/run_issue20.sh [LOG_DIR]
#
# Run it in a quiet window (nothing else running: a figure taken under load is not a figure),
# from a checkout with its Python environment active (numba installed). It takes about 6-8
# minutes on a quiet 2-core machine; each benchmark's full output is kept in LOG_DIR (default:
# a new temporary folder). Exit status 1 when a target is not met or a benchmark fails.
# QUICK=1 runs the first three with --quick (a smoke test of the script, not figures).
#
#   bench_learning   Mountain Car UQL and MCRDR-FULL against the limit loop (>= 0.8x, >= 0.6x),
#                    the car against the naive gymnasium loop (>= 60x), interleaved in one process
#   bench_parse      rdrkit check on a 16,000-rule file (<= 1.5 s wall)
#   bench_classify   the public classify on the paper's small trees (<= 4 us a case)
#   bench_reproduce  rdrkit reproduce --jobs 2 against --jobs 1 (>= 1.8x wall), every output
#                    byte-identical to experiments/full-run
set -uo pipefail
cd "$(dirname "$0")/.."
LOG="${1:-$(mktemp -d -t issue20-XXXXXX)}"
mkdir -p "$LOG"
export PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}"
echo "issue 20 benchmarks from $PWD ($(git rev-parse --short HEAD 2>/dev/null || echo '?')), logs in $LOG"
echo "python: $(command -v python); $(python -c 'import numba; print("numba", numba.__version__)')"
start=$(date +%s)
status=0
for bench in bench_learning bench_parse bench_classify bench_reproduce; do
    t0=$(date +%s)
    echo "== $bench  ($(date -u +%H:%M:%S) UTC; load $(cut -d' ' -f1-3 /proc/loadavg))"
    case "$bench" in
        bench_reproduce) args=(--rounds 2) ;;  # best of two rounds: the wall-time ratio is noisy
        *) args=(${QUICK:+--quick}) ;;
    esac
    python "benchmarks/$bench.py" "${args[@]}" >"$LOG/$bench.log" 2>&1
    rc=$?
    [ "$rc" -ne 0 ] && status=1
    grep -v '^RESULT' "$LOG/$bench.log" | sed 's/^/   /'
    echo "   ($bench: exit $rc, $(($(date +%s) - t0)) s)"
    if ! grep -q '^RESULT' "$LOG/$bench.log"; then
        printf 'RESULT\t%s\t(no result: the benchmark failed, see %s)\t-\t-\tNOT MET\t-\n' \
            "$bench" "$LOG/$bench.log" >>"$LOG/$bench.log"
    fi
done
echo
echo "== issue 20: every target ($(($(date +%s) - start)) s in all; $(date -u +%H:%M:%S) UTC)"
{
    printf 'benchmark\tmeasured\tfigure\ttarget\tverdict\tload (1 5 15 min)\n'
    cat "$LOG"/bench_*.log | grep '^RESULT' | cut -f2-
} | column -t -s $'\t'
exit $status

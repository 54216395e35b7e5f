"""A small benchmark from Python, then its results read back from the store.

run_benchmark runs every (scenario, planner, seed) in a fresh worker process (so seeds mean
the same as in a new shell) and writes results.jsonl/csv, benchmark.db, plots and report.md.
Usage: python examples/06_benchmark_and_read_back.py [OUT_DIR]   (default: a temporary directory)
"""

import sys
import tempfile
from pathlib import Path

from motionlab import builtin_scenario, read_records, run_benchmark


def main(out: Path) -> int:
    out.mkdir(parents=True, exist_ok=True)
    records, summaries, report = run_benchmark(
        [builtin_scenario("empty")], ["rrtconnect", "prm"], seeds=2, time_limit=1.0, out=out, jobs=2
    )
    for summary in summaries:  # one per (scenario, planner config)
        print(f"{summary.config}: {summary.successes}/{summary.runs} solved")
    # Read the runs back from disk: results.jsonl is the source of truth (one RunRecord per row).
    stored = read_records(out / "results.jsonl")
    for record in sorted(stored.values(), key=lambda r: (r.config, r.seed)):
        print(f"{record.config} seed {record.seed}: solved: {record.solved}  verified: {record.verified}  length: {record.length:.3f}")
    print(f"records read back: {len(stored)}  report: {report.name}")
    same = sorted(stored) == sorted(record.key for record in records)
    return 0 if same and all(record.solved and record.verified for record in stored.values()) else 1


if __name__ == "__main__":  # required: the benchmark's workers come from a multiprocessing fork server
    if len(sys.argv) > 1:
        sys.exit(main(Path(sys.argv[1])))
    with tempfile.TemporaryDirectory() as tmp:
        sys.exit(main(Path(tmp)))

"""``python -m ddpg_sb3.bench <command>``, or ``ddpg-bench <command>`` once installed.

- ``run SPEC.yml [--runs-dir DIR] [--address ADDR] [--num-cpus N]``: check the spec, then
  run every unfinished run on Ray (finished ones are skipped, interrupted ones resume from
  their last checkpoint). Run it again, with the same arguments, to resume a sweep.
- ``check SPEC.yml``: only the spec check, and what ``run`` would do.
- ``report RUNS_DIR [--out DIR]``: the Markdown report (curves, Table 1, rliable aggregates,
  raw CSV) of the runs in ``RUNS_DIR`` (default ``RUNS_DIR/report``).

Exit status: 0 when everything ran, 1 when a run failed, 2 for a bad spec, 130 when stopped
(Ctrl-C or ``kill -INT``; ``kill`` works too, through Ray's own handler).
"""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Sequence

from ddpg_sb3.bench.spec import SpecError, load_spec


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="python -m ddpg_sb3.bench", description=__doc__.split("\n\n")[0]
    )
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="start or resume the runs of a spec")
    check = commands.add_parser("check", help="check a spec and show what run would do")
    for sub in (run, check):
        sub.add_argument("spec", help="a spec YAML file (see benchmarks/specs/)")
        sub.add_argument("--runs-dir", help="where the run folders go (default: the spec's)")
    run.add_argument(
        "--address", help="an existing Ray cluster (default: start a private local Ray)"
    )
    run.add_argument("--num-cpus", type=int, help="CPUs of the local Ray (default: all)")
    run.add_argument(
        "--progress-every", type=float, default=30.0, help="seconds between progress lines"
    )
    report = commands.add_parser("report", help="write the report of a runs folder")
    report.add_argument("runs_dir")
    report.add_argument("--out", help="report folder (default: RUNS_DIR/report)")
    report.add_argument(
        "--reps", type=int, default=2000, help="bootstrap resamples for the intervals"
    )
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))

    if args.command == "report":
        from ddpg_sb3.bench.report import write_report

        path = write_report(args.runs_dir, args.out, reps=args.reps)
        print(f"report: {path}")
        return
    try:
        spec = load_spec(args.spec, args.runs_dir)
        from ddpg_sb3.bench.sweep import plan, run_sweep

        states = plan(spec)
    except SpecError as exc:
        print(f"error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
    if args.command == "check":
        counts: dict[str, int] = {}
        for state in states:
            counts[state.status] = counts.get(state.status, 0) + 1
        print(f"{spec.path}: OK, {len(states)} runs in {spec.runs_dir}: {counts}")
        for state in states:
            print(f"  {state.status:9s} {state.run.key} (budget {state.run.budget})")
        return
    # A sweep started in the background (`nohup ... &`) inherits an ignored SIGINT: restore
    # it, so that `kill -INT <pid>` stops the sweep as Ctrl-C does (Ray stops its workers; each
    # run keeps its last checkpoint).
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        result = run_sweep(
            spec, address=args.address, num_cpus=args.num_cpus, progress_every=args.progress_every
        )
    except KeyboardInterrupt:
        raise SystemExit(130) from None  # run_sweep said how to resume
    raise SystemExit(0 if result.ok else 1)

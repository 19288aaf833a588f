"""The benchmark harness: multi-seed sweeps of any rl_zoo3 algorithm (and ``ddpg_paper``) on
this project's tasks, on Ray, resumable, with a Table-1-style report.

    python -m ddpg_sb3.bench run benchmarks/specs/smoke.yml     # start or resume a sweep
    python -m ddpg_sb3.bench report benchmarks/results/smoke    # curves, tables, rliable

In Python::

    from ddpg_sb3 import bench

    spec = bench.load_spec("benchmarks/specs/smoke.yml")   # checked: SpecError lists problems
    result = bench.run_sweep(spec)                          # local Ray, one CPU per run
    bench.write_report(spec.runs_dir)

Modules: :mod:`~ddpg_sb3.bench.spec` (the spec format and its checks),
:mod:`~ddpg_sb3.bench.run` (one run: training, evaluation, checkpoints, resume),
:mod:`~ddpg_sb3.bench.store` (the files of a run folder and its status),
:mod:`~ddpg_sb3.bench.provenance` (what a run records of how it was made),
:mod:`~ddpg_sb3.bench.sweep` (the sweep, on Ray),
:mod:`~ddpg_sb3.bench.baselines` (random policy, planner), :mod:`~ddpg_sb3.bench.episodes`
(training-episode logs, "solved" marks), :mod:`~ddpg_sb3.bench.scores` (loading and
normalizing scores),
:mod:`~ddpg_sb3.bench.aggregate` and :mod:`~ddpg_sb3.bench.report` (the report).
"""

from ddpg_sb3.bench.report import write_report
from ddpg_sb3.bench.run import execute_run
from ddpg_sb3.bench.spec import SUITES, RunConfig, Spec, SpecError, load_spec
from ddpg_sb3.bench.sweep import SweepResult, plan, run_sweep

__all__ = [
    "SUITES",
    "RunConfig",
    "Spec",
    "SpecError",
    "SweepResult",
    "execute_run",
    "load_spec",
    "plan",
    "run_sweep",
    "write_report",
]

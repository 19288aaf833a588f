"""Runs the runs of a spec on Ray, one CPU each, skipping finished ones, resuming the others,
with a progress line.

Ray is the engine: by default a private local Ray instance with one worker per CPU of this
machine (``num_cpus``), whatever other Ray runs there; with ``address`` the runs go to an
existing Ray cluster (``ray start --head`` on one node, ``ray start --address=<head>:6379`` on
the others), and ``runs_dir`` must then be a folder every node sees at the same path. A run
lost with its node is retried by Ray (``max_retries`` of the spec) and resumes from its last
checkpoint; a run that raises is reported as failed (its ``error.txt`` has the traceback) and
the others go on. The driver holds a lock on ``runs_dir`` so that two sweeps never write the
same run folders.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any, TextIO

from ddpg_sb3.bench.baselines import (
    mismatched_baselines,
    missing_baselines,
    write_random_baseline,
)
from ddpg_sb3.bench.provenance import command_line
from ddpg_sb3.bench.run import execute_run, no_checkpoint_message
from ddpg_sb3.bench.spec import RunConfig, Spec, SpecError
from ddpg_sb3.bench.store import (
    FINISHED,
    RESUMABLE,
    STRANDED,
    BaselineCache,
    RunStore,
    atomic_write_text,
    exclusive_lock,
)
from ddpg_sb3.problems import Problem


@dataclasses.dataclass
class RunState:
    """Where one run of a spec stands before a sweep starts."""

    run: RunConfig
    folder: Path
    status: str  # PENDING, FINISHED or RESUMABLE (ddpg_sb3.bench.store)
    step: int = 0  # of the last checkpoint, or the final step when finished


@dataclasses.dataclass
class SweepResult:
    """What a sweep did: run keys per outcome."""

    finished: list[str] = dataclasses.field(default_factory=list)
    skipped: list[str] = dataclasses.field(default_factory=list)
    failed: dict[str, str] = dataclasses.field(default_factory=dict)  # key -> error.txt path

    @property
    def ok(self) -> bool:
        return not self.failed


def plan(spec: Spec) -> list[RunState]:
    """The state of every run of ``spec`` in ``spec.runs_dir``. Raises :class:`SpecError`
    when a run folder holds a run with other settings (another seed list is fine, other
    hyper-parameters are not): resuming it would mix two experiments in one curve; and when
    the folder's random baseline of an env was measured with other ``env_kwargs`` than the
    spec's runs of it use (it normalizes every run of that env in the folder)."""
    states, problems = [], []
    baselines = BaselineCache(spec.runs_dir / "baselines")
    for env_id, recorded in mismatched_baselines(spec.env_kwargs, baselines.folder).items():
        problems.append(
            Problem(
                str(spec.path),
                "baselines",
                env_id,
                f"the runs folder holds a random baseline of {env_id} measured with env_kwargs "
                f"{recorded!r} ({baselines.path(env_id)}), the spec's runs use "
                f"{spec.env_kwargs[env_id]!r}: it normalizes every run of {env_id} in the folder, "
                "so use another runs_dir for these runs (or, if no run there uses those "
                "env_kwargs, move that file away and it is measured again)",
            )
        )
    for run in spec.runs:
        folder = spec.runs_dir / run.key
        store = RunStore(folder)
        recorded = store.config()
        if recorded is not None:
            differences = run.differences(recorded["config"])
            if differences:
                problems.append(
                    Problem(
                        str(spec.path),
                        f"algorithms.{run.name}",
                        "runs_dir",
                        f"{folder} was run with other settings ({'; '.join(differences)}): use "
                        "another runs_dir or another algorithm name, or move that folder away",
                    )
                )
                continue
        status = store.status(run.budget)
        if status.state == STRANDED:
            problems.append(
                Problem(
                    str(spec.path),
                    f"algorithms.{run.name}",
                    "budget",
                    no_checkpoint_message(store, run),
                )
            )
        elif status.state == FINISHED and not status.marked_done:
            # Trained to the budget, but a kill prevented done.json: the run writes it.
            states.append(RunState(run, folder, RESUMABLE, status.step))
        else:
            states.append(RunState(run, folder, status.state, status.step))
    if problems:
        raise SpecError(problems)
    return states


@contextlib.contextmanager
def locked(runs_dir: Path) -> Iterator[None]:
    """Holds an exclusive lock on ``runs_dir`` (fails at once if another sweep holds it)."""
    with exclusive_lock(
        runs_dir / ".sweep.lock",
        lambda holder: (
            f"another sweep is writing {runs_dir} ({holder}); wait for it or stop it "
            "(its runs resume where they stopped)"
        ),
        holder=command_line(),
    ):
        yield


def _format_steps(steps: float) -> str:
    return f"{steps / 1000:.1f}k" if steps >= 1000 else f"{steps:.0f}"


# progress.json statuses of a run that holds a worker: setting up (env, checkpoint), training.
ACTIVE = ("starting", "running")


class Progress:
    """The live progress line: runs done / running / failed / queued, and steps per second
    (from each running run's ``progress.json``)."""

    def __init__(self, states: list[RunState], out: TextIO) -> None:
        self.states = {s.run.key: s for s in states}
        self.out = out
        self.start = time.time()
        self.done: set[str] = set()
        self.failed: set[str] = set()

    def line(self, pending: set[str]) -> str:
        running, rates = [], []
        for key in sorted(pending):
            info = RunStore(self.states[key].folder).progress()
            if info and info.get("status") in ACTIVE and info.get("updated", 0) >= self.start:
                running.append((key, info))
                rates.append(info.get("steps_per_s", 0.0))
        elapsed = time.strftime("%H:%M:%S", time.gmtime(time.time() - self.start))
        parts = [
            f"[{elapsed}] {len(self.done)}/{len(self.states)} done",
            f"{len(running)} running",
            f"{len(self.failed)} failed",
            f"{len(pending) - len(running)} queued",
            f"{sum(rates):.0f} steps/s",
        ]
        details = [
            f"{key} {_format_steps(info['step'])}/{_format_steps(info['budget'])} "
            f"{info.get('steps_per_s', 0):.0f}/s"
            if "step" in info
            else f"{key} starting"
            for key, info in running[:4]
        ]
        return " | ".join(parts) + (" | " + "; ".join(details) if details else "")

    def print(self, text: str) -> None:
        print(text, file=self.out, flush=True)


def _init_ray(address: str | None, num_cpus: int | None) -> bool:
    """Starts (or connects to) Ray; returns whether this call started it."""
    import ray

    if ray.is_initialized():
        return False
    if address is not None:
        ray.init(address=address, log_to_driver=False)
    else:
        # "local": a private instance even beside a running cluster (`ray start --head`) or
        # with RAY_ADDRESS set, both of which ray.init() without an address would join.
        ray.init(
            address="local",
            num_cpus=num_cpus or os.cpu_count() or 1,
            include_dashboard=False,
            log_to_driver=False,  # each run writes its own log.txt
        )
    return True


def run_sweep(
    spec: Spec,
    address: str | None = None,
    num_cpus: int | None = None,
    progress_every: float = 30.0,
    out: TextIO = sys.stdout,
) -> SweepResult:
    """Runs every unfinished run of ``spec`` (and the missing random-policy baselines) on Ray
    and waits for them; a finished run is skipped, an interrupted one resumes."""
    import ray

    states = plan(spec)
    result = SweepResult(skipped=[s.run.key for s in states if s.status == FINISHED])
    todo = [s for s in states if s.status != FINISHED]
    resuming = [s for s in todo if s.status == RESUMABLE]
    progress = Progress(states, out)
    progress.done.update(result.skipped)
    progress.print(
        f"{spec.path}: {len(states)} runs in {spec.runs_dir}: {len(result.skipped)} finished "
        f"(skipped), {len(resuming)} to resume, {len(todo) - len(resuming)} to start"
    )
    for state in resuming:
        progress.print(f"  resume {state.run.key} at step {state.step} of {state.run.budget}")
    baselines_dir = spec.runs_dir / "baselines"
    missing = missing_baselines(
        spec.env_ids, baselines_dir, spec.baseline_episodes, spec.env_kwargs
    )
    if not todo and not missing:
        return result

    with locked(spec.runs_dir):
        # The spec as it was run (several specs may share one runs folder).
        (spec.runs_dir / "specs").mkdir(exist_ok=True)
        atomic_write_text(spec.runs_dir / "specs" / spec.path.name, spec.path.read_text())
        started = _init_ray(address, num_cpus)
        try:
            command = command_line()
            remote_run = ray.remote(num_cpus=1, max_retries=spec.max_retries)(execute_run)
            remote_baseline = ray.remote(num_cpus=1, max_retries=spec.max_retries)(
                write_random_baseline
            )
            futures: dict[Any, str] = {}
            for env_id in missing:
                ref = remote_baseline.remote(
                    env_id,
                    str(baselines_dir),
                    spec.baseline_episodes,
                    env_kwargs=spec.env_kwargs.get(env_id),
                )
                futures[ref] = f"baseline {env_id}"
            for state in todo:
                futures[remote_run.remote(state.run, str(state.folder), command)] = state.run.key
            _wait(futures, progress, result, progress_every)
        except KeyboardInterrupt:
            progress.print("interrupted: run the same command again to resume")
            raise
        finally:
            if started:
                ray.shutdown()
    progress.print(
        f"sweep over: {len(result.finished)} finished now, {len(result.skipped)} skipped, "
        f"{len(result.failed)} failed"
    )
    for key, error in result.failed.items():
        progress.print(f"  FAILED {key}: see {error}")
    return result


def _wait(
    futures: dict[Any, str], progress: Progress, result: SweepResult, progress_every: float
) -> None:
    import ray

    run_keys = set(progress.states)
    pending = dict(futures)
    last_line = 0.0
    while pending:
        ready, _ = ray.wait(list(pending), num_returns=1, timeout=min(progress_every, 5.0))
        for ref in ready:
            key = pending.pop(ref)
            try:
                ray.get(ref)
            except Exception as exc:  # the run's own error, or Ray's (worker died, retries out)
                if key in run_keys:
                    error = progress.states[key].folder / "error.txt"
                    result.failed[key] = str(error) if error.is_file() else repr(exc)
                    progress.failed.add(key)
                else:
                    result.failed[key] = repr(exc)
                progress.print(f"failed: {key}: {type(exc).__name__}")
                continue
            if key in run_keys:
                result.finished.append(key)
                progress.done.add(key)
            progress.print(f"finished: {key}")
        now = time.time()
        if ready or now - last_line >= progress_every:
            progress.print(progress.line({k for k in pending.values() if k in run_keys}))
            last_line = now

"""The files of one run folder, written so that a kill at any instant loses at most the work
since the last checkpoint and never corrupts what was written before.

    <runs_dir>/<name>/<env>/seed_<k>/
        run.json            the run's configuration, first command, versions, git commit
        attempts.jsonl      one line per start or resume (time, host, command, from which step)
        zoo_config.yml      the merged zoo entry rl_zoo3 reads for this run
        evaluations.csv     one row per evaluation, appended (and flushed) as it happens
        episodes.csv        with the spec's ``episode_log``: one row per training episode
                            (``ddpg_sb3.bench.episodes``), appended (and flushed) likewise
        checkpoints/        latest.json -> step_<N>/ (model, replay buffer, VecNormalize,
                            random states); only the latest is kept
        progress.json       steps, steps/s (rewritten every few seconds while running)
        done.json           written when the budget is reached
        error.txt           the traceback of the last failed attempt
        log.txt             stdout and stderr of every attempt
        zoo/                rl_zoo3's own run folders (Monitor files of training episodes)

Atomic writes: a file is written beside its destination and renamed over it (``os.replace``),
a checkpoint is a folder written under a temporary name and renamed, and ``latest.json``
(itself replaced atomically) is what names the current checkpoint. The CSVs are only appended
to; a row cut by a kill has no line end and is ignored when read.
"""

from __future__ import annotations

import contextlib
import csv
import fcntl
import io
import json
import math
import os
import shutil
import socket
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ddpg_sb3.bench.episodes import EPISODE_COLUMNS
from ddpg_sb3.bench.provenance import command_line, git_state, machine_info, package_versions

CSV_COLUMNS = (
    "algo",
    "env",
    "seed",
    "step",
    "return",
    "return_std",
    "episodes",
    "episode_length",
    "wall_time_s",
    # Share of the evaluation's episodes whose last step had info["is_success"]; empty for a
    # task without success and in files written before the column existed (read as NaN).
    "success_rate",
    # The critic's mean Q(s, mu(s)) over the evaluation's steps, and the mean discounted return
    # that followed them (ddpg_sb3.bench.run.ValueTrace); empty for an algorithm without a
    # deterministic actor and critic, and in files written before the columns existed.
    "value_estimate",
    "value_realized",
)
#: The columns that may be empty (read as NaN).
OPTIONAL_COLUMNS = ("success_rate", "value_estimate", "value_realized")


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Writes ``data`` to ``path`` so that readers see the old or the new file, never a part."""
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:  # a Ctrl-C mid-write too: leave no half-written temporary behind
        tmp.unlink(missing_ok=True)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode())


def write_json(path: Path, data: Any) -> None:
    atomic_write_text(path, json.dumps(data, indent=2, sort_keys=True, default=str) + "\n")


def read_json(path: Path) -> Any:
    return json.loads(path.read_text()) if path.is_file() else None


def read_csv_rows(path: Path) -> list[dict[str, str]]:
    """The complete rows of an appended CSV file (a last row cut by a kill is left out)."""
    if not path.is_file():
        return []
    text = path.read_text()
    if text and not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]  # the row a kill cut short
    return list(csv.DictReader(io.StringIO(text)))


def upgrade_csv_columns(path: Path, columns: tuple[str, ...]) -> None:
    """Rewrites a CSV written with fewer columns (an older version) with ``columns``, the new
    ones empty in the old rows, so that rows appended now line up with the header. A file with
    a column ``columns`` lacks is refused: it comes from a newer version."""
    with open(path) as f:
        header = next(csv.reader([f.readline()]), [])
    if tuple(header) == columns:
        return
    unknown = [c for c in header if c not in columns]
    if unknown:
        raise ValueError(
            f"{path} has columns {unknown} that this version does not write (expected "
            f"{list(columns)}): it was written by a newer version"
        )
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns, restval="", lineterminator="\n")
    writer.writeheader()
    writer.writerows(read_csv_rows(path))
    atomic_write_text(path, buffer.getvalue())


def append_csv_row(path: Path, columns: tuple[str, ...], row: dict[str, Any]) -> None:
    """Appends one row (and the header to a new file) and forces it to disk; a file of an
    older version's columns is first rewritten with these (:func:`upgrade_csv_columns`)."""
    new = not path.is_file() or path.stat().st_size == 0
    if not new:
        upgrade_csv_columns(path, columns)
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n")
    if new:
        writer.writeheader()
    writer.writerow({key: row[key] for key in columns})
    with open(path, "a") as f:
        f.write(buffer.getvalue())
        f.flush()
        os.fsync(f.fileno())


def keep_csv_rows_until(
    path: Path, columns: tuple[str, ...], rows: list[dict[str, Any]], step: int
) -> list[dict[str, Any]]:
    """Rewrites the CSV at ``path`` (whose complete rows, read, are ``rows``) with the rows of
    steps <= ``step`` and returns the rows it removed."""
    kept = [r for r in rows if r["step"] <= step]
    on_disk = path.read_text() if path.is_file() else ""
    complete = on_disk.endswith("\n") or not on_disk
    if len(kept) == len(rows) and complete:
        return []
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for row in kept:
        writer.writerow({key: row[key] for key in columns})
    atomic_write_text(path, buffer.getvalue())
    return [r for r in rows if r["step"] > step]


@contextlib.contextmanager
def exclusive_lock(lock_file: Path, busy: Callable[[str], str], holder: str = "") -> Iterator[None]:
    """Holds an exclusive lock on ``lock_file`` (``flock``: the system releases it when the
    process dies) with this process and ``holder`` written into it; raises ``RuntimeError``
    with ``busy(<what the holding process wrote>)`` at once when another process holds it."""
    lock_file.parent.mkdir(parents=True, exist_ok=True)
    with open(lock_file, "a+") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.seek(0)
            raise RuntimeError(busy(lock.read().strip())) from None
        lock.truncate(0)
        lock.write(
            f"pid {os.getpid()} on {socket.gethostname()}{': ' + holder if holder else ''}\n"
        )
        lock.flush()
        yield


@dataclass(frozen=True)
class Checkpoint:
    """A complete checkpoint folder (model, buffer, VecNormalize statistics, random state)."""

    step: int
    folder: Path

    @property
    def model(self) -> Path:
        # rl_zoo3 / ddpg_sb3.zoo names: -i <this> also loads the two companions below.
        return self.folder / f"rl_model_{self.step}_steps.zip"

    @property
    def replay_buffer(self) -> Path:
        return self.folder / f"rl_model_replay_buffer_{self.step}_steps.pkl"

    @property
    def vecnormalize(self) -> Path:
        return self.folder / f"rl_model_vecnormalize_{self.step}_steps.pkl"

    @property
    def state(self) -> Path:
        return self.folder / "state.pkl"


def _evaluation_cells(row: dict[str, Any]) -> dict[str, Any]:
    """``row`` with its optional columns as written to the CSV: empty where there is none."""

    def cell(value: Any) -> Any:
        missing = value is None or value == "" or math.isnan(float(value))
        return "" if missing else value

    return {**row, **{column: cell(row.get(column)) for column in OPTIONAL_COLUMNS}}


#: Where a run folder stands against a budget (:meth:`RunStore.status`).
PENDING, RESUMABLE, FINISHED, STRANDED = "pending", "resumable", "finished", "stranded"


@dataclass(frozen=True)
class RunStatus:
    """Where a run folder stands against a budget.

    ``state`` is :data:`PENDING` (nothing trained yet), :data:`RESUMABLE` (a checkpoint below
    the budget), :data:`FINISHED` (trained to the budget; ``step`` is its final step) or
    :data:`STRANDED` (finished at a smaller budget, and without the checkpoint to continue
    from: committed results carry none).
    """

    state: str
    step: int = 0
    checkpoint: Checkpoint | None = None
    marked_done: bool = False  # done.json records the budget (a kill can prevent that write)


class RunStore:
    """Reads and writes the files of one run folder (see the module docstring)."""

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self.run_json = self.folder / "run.json"
        self.attempts = self.folder / "attempts.jsonl"
        self.zoo_config = self.folder / "zoo_config.yml"
        self.csv = self.folder / "evaluations.csv"
        self.episodes_csv = self.folder / "episodes.csv"
        self.checkpoints = self.folder / "checkpoints"
        self.latest = self.checkpoints / "latest.json"
        self.progress_json = self.folder / "progress.json"
        self.done_json = self.folder / "done.json"
        self.error_txt = self.folder / "error.txt"
        self.log_txt = self.folder / "log.txt"
        self.zoo_dir = self.folder / "zoo"

    # Configuration and attempts --------------------------------------------------------------

    def config(self) -> dict[str, Any] | None:
        return read_json(self.run_json)

    def write_config(self, record: dict[str, Any], command: str) -> None:
        """Writes ``run.json`` once, at the run's first start."""
        self.folder.mkdir(parents=True, exist_ok=True)
        if not self.run_json.is_file():
            write_json(
                self.run_json,
                {
                    "config": record,
                    "command": command,
                    "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                    "versions": package_versions(),
                    "git": git_state(),
                    "machine": machine_info(),
                },
            )

    def write_zoo_config(self, env_id: str, entry: dict[str, Any]) -> Path:
        """The run's merged zoo entry as an rl_zoo3 YAML file (what rl_zoo3 reads)."""
        atomic_write_text(self.zoo_config, yaml.safe_dump({env_id: entry}, sort_keys=False))
        return self.zoo_config

    def append_attempt(self, info: dict[str, Any]) -> None:
        line = {
            "time": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            "host": socket.gethostname(),
            "pid": os.getpid(),
            "command": command_line(),
            "git": git_state(),
            "versions": package_versions(),
            "machine": machine_info(),
            **info,
        }
        with open(self.attempts, "a") as f:
            f.write(json.dumps(line, sort_keys=True, default=str) + "\n")

    def attempt_lines(self) -> list[dict[str, Any]]:
        if not self.attempts.is_file():
            return []
        return [json.loads(line) for line in self.attempts.read_text().splitlines() if line]

    # Evaluations -----------------------------------------------------------------------------

    def evaluations(self) -> list[dict[str, Any]]:
        """The complete rows of ``evaluations.csv`` (a last row cut by a kill is left out)."""
        rows = []
        for row in read_csv_rows(self.csv):
            rows.append(
                {
                    **row,
                    "seed": int(row["seed"]),
                    "step": int(row["step"]),
                    "return": float(row["return"]),
                    "return_std": float(row["return_std"]),
                    "episodes": int(row["episodes"]),
                    "episode_length": float(row["episode_length"]),
                    "wall_time_s": float(row["wall_time_s"]),
                    # missing (None) in a file from before the column, empty without a value
                    **{column: float(row.get(column) or "nan") for column in OPTIONAL_COLUMNS},
                }
            )
        return rows

    def append_evaluation(self, row: dict[str, Any]) -> None:
        """Appends one row and forces it to disk (a crash right after loses nothing). An
        optional column that is missing or NaN (a task without success) is written empty."""
        append_csv_row(self.csv, CSV_COLUMNS, _evaluation_cells(row))

    def keep_evaluations_until(self, step: int) -> list[dict[str, Any]]:
        """Rewrites the CSV with the rows of steps <= ``step`` (those a resume from the
        checkpoint at ``step`` does not redo) and returns the rows it removed."""
        rows = self.evaluations()
        cells = [_evaluation_cells(row) for row in rows]
        keep_csv_rows_until(self.csv, CSV_COLUMNS, cells, step)
        return [row for row in rows if row["step"] > step]

    # Training episodes (episode_log) ---------------------------------------------------------

    def episodes(self) -> list[dict[str, Any]]:
        """The complete rows of ``episodes.csv`` (empty without ``episode_log``)."""
        return [
            {
                **row,
                "episode": int(row["episode"]),
                "step": int(row["step"]),
                "score": float(row["score"]),
                "score_std": float(row["score_std"]),
                "score_min": float(row["score_min"]),
                "score_max": float(row["score_max"]),
                "envs": int(row["envs"]),
                "length": float(row["length"]),
                "wall_time_s": float(row["wall_time_s"]),
            }
            for row in read_csv_rows(self.episodes_csv)
        ]

    def append_episode(self, row: dict[str, Any]) -> None:
        """Appends one training episode's row and forces it to disk."""
        append_csv_row(self.episodes_csv, EPISODE_COLUMNS, row)

    def keep_episodes_until(self, step: int) -> list[dict[str, Any]]:
        """As :meth:`keep_evaluations_until`, for ``episodes.csv``."""
        return keep_csv_rows_until(self.episodes_csv, EPISODE_COLUMNS, self.episodes(), step)

    # Checkpoints -------------------------------------------------------------------------------

    def latest_checkpoint(self) -> Checkpoint | None:
        """The checkpoint ``latest.json`` names, if its folder is complete."""
        info = read_json(self.latest)
        if info is None:
            return None
        checkpoint = Checkpoint(int(info["step"]), self.checkpoints / info["folder"])
        if not (checkpoint.model.is_file() and checkpoint.state.is_file()):
            raise RuntimeError(
                f"{self.latest} names {checkpoint.folder}, which is incomplete: the run folder "
                "was changed by hand; move it away to restart the run"
            )
        return checkpoint

    @contextlib.contextmanager
    def new_checkpoint(self, step: int) -> Iterator[Checkpoint]:
        """Yields a checkpoint in a temporary folder to write into; on success renames it into
        place, points ``latest.json`` at it and deletes the previous ones."""
        self.checkpoints.mkdir(parents=True, exist_ok=True)
        tmp = self.checkpoints / f".tmp_step_{step}"
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir()
        yield Checkpoint(step, tmp)
        final = self.checkpoints / f"step_{step}"
        shutil.rmtree(final, ignore_errors=True)  # left by a kill between rename and pointer
        os.rename(tmp, final)
        write_json(self.latest, {"step": step, "folder": final.name})
        for old in self.checkpoints.iterdir():
            if old.is_dir() and old.name != final.name:
                shutil.rmtree(old, ignore_errors=True)

    # Status ------------------------------------------------------------------------------------

    def write_progress(self, info: dict[str, Any]) -> None:
        write_json(self.progress_json, {**info, "updated": time.time()})

    def progress(self) -> dict[str, Any] | None:
        try:
            return read_json(self.progress_json)
        except json.JSONDecodeError:  # written atomically; only a hand edit gets here
            return None

    def done(self) -> dict[str, Any] | None:
        return read_json(self.done_json)

    def status(self, budget: int) -> RunStatus:
        """Where this folder's run stands against ``budget`` steps."""
        done = self.done()
        checkpoint = self.latest_checkpoint()
        if done is not None and done["steps"] >= budget:
            return RunStatus(FINISHED, done["steps"], checkpoint, marked_done=True)
        if checkpoint is not None and checkpoint.step >= budget:
            return RunStatus(FINISHED, checkpoint.step, checkpoint)
        if checkpoint is not None:
            return RunStatus(RESUMABLE, checkpoint.step, checkpoint)
        if done is not None:
            return RunStatus(STRANDED, done["steps"])
        return RunStatus(PENDING)

    def mark_done(self, info: dict[str, Any]) -> None:
        write_json(self.done_json, info)
        if self.error_txt.is_file():
            self.error_txt.unlink()

    def clear_done(self) -> None:
        """A larger budget reopens a finished run."""
        if self.done_json.is_file():
            self.done_json.unlink()

    def write_error(self, text: str) -> None:
        atomic_write_text(self.error_txt, text)

    def error(self) -> str | None:
        return self.error_txt.read_text() if self.error_txt.is_file() else None

    @contextlib.contextmanager
    def exclusive(self) -> Iterator[None]:
        """Holds an exclusive lock on the run folder while a process trains in it, so that a
        second process (say, a worker a killed driver left behind) fails instead of writing
        the same files."""
        with exclusive_lock(
            self.folder / ".run.lock",
            lambda holder: f"{self.folder} is being trained by another process ({holder})",
        ):
            yield

    @contextlib.contextmanager
    def logging_to_file(self) -> Iterator[None]:
        """Sends this process's ``sys.stdout`` and ``sys.stderr`` to ``log.txt`` (appended)."""
        self.folder.mkdir(parents=True, exist_ok=True)
        with open(self.log_txt, "a", buffering=1) as log:
            with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
                yield


class BaselineCache:
    """Per-env baseline returns, one JSON file per env in ``folder`` (written by parallel
    tasks, so never one shared file)."""

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)

    def path(self, env_id: str) -> Path:
        return self.folder / f"{env_id.replace('/', '-')}.json"

    def read(self, env_id: str) -> dict[str, Any] | None:
        return read_json(self.path(env_id))

    def write(self, env_id: str, record: dict[str, Any]) -> Path:
        self.folder.mkdir(parents=True, exist_ok=True)
        path = self.path(env_id)
        write_json(path, {**record, "versions": package_versions(), "git": git_state()})
        return path

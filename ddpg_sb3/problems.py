"""The problems a checked file reports: the zoo config checker (:mod:`ddpg_sb3.zoo.validation`)
and the benchmark spec checker (:mod:`ddpg_sb3.bench.spec`) collect every problem of a file
before anything runs, each naming the file, the entry and the key."""

from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Iterable


@dataclasses.dataclass(frozen=True)
class Problem:
    """One problem of a checked file."""

    file: str
    entry: str
    key: str
    message: str

    def __str__(self) -> str:
        return f"{self.file}: entry {self.entry!r}: key {self.key!r}: {self.message}"


class ProblemsError(ValueError):
    """A checked file has problems; ``problems`` lists them all. Subclasses name the kind of
    file in :attr:`what`."""

    what = "file"

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = problems
        lines = "\n".join(f"  {p}" for p in problems)
        super().__init__(f"invalid {self.what} ({len(problems)} problem(s)):\n{lines}")


def did_you_mean(word: str, known: Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` naming the closest of ``known`` to ``word``, or ``""``."""
    close = difflib.get_close_matches(word, list(known), n=1)
    return f"; did you mean {close[0]!r}?" if close else ""

"""The report's stability columns against hand-computed values."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from ddpg_sb3.bench.scores import Normalizer, final_scores
from ddpg_sb3.bench.stability import algorithm_summary, run_stability

ENV = "ddpg_envs/CartpoleSwingup-v0"
# Random 0 and reference 100: a return of R scores R / 100.
NORMALIZE = Normalizer(
    random={ENV: 0.0},
    reference={ENV: 100.0},
    source={ENV: "planner"},
    random_episodes={ENV: 100},
    label={ENV: "planner"},
)


def evaluations(curves: dict[tuple[str, int], list[float]]) -> pd.DataFrame:
    rows = [
        {"algo": algo, "env": ENV, "seed": seed, "step": 1000 * index, "return": value}
        for (algo, seed), values in curves.items()
        for index, value in enumerate(values)
    ]
    return pd.DataFrame(rows)


def test_drop_and_last_fifth_hand_computed() -> None:
    # 11 evaluations: the last 20% are the last ceil(2.2) = 3.
    curves = {
        ("ddpg", 0): [0, 10, 20, 30, 40, 90, 80, 70, 60, 50, 40],  # best 0.9, final 0.4
        ("ddpg", 1): [0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 95],  # still rising: no drop
    }
    frame = evaluations(curves)
    stability = run_stability(frame, final_scores(frame, NORMALIZE), NORMALIZE)
    first = stability[stability["seed"] == 0].iloc[0]
    assert first["final"] == pytest.approx(0.4)
    assert first["best"] == pytest.approx(0.9)
    assert first["drop"] == pytest.approx(0.5)
    assert first["last_fifth"] == pytest.approx((0.6 + 0.5 + 0.4) / 3)
    second = stability[stability["seed"] == 1].iloc[0]
    assert second["drop"] == pytest.approx(0.0)
    assert second["last_fifth"] == pytest.approx((0.8 + 0.9 + 0.95) / 3)

    summary = algorithm_summary(stability).set_index("algo").loc["ddpg"]
    assert summary["runs"] == 2
    assert summary["median_drop"] == pytest.approx(0.25)
    assert summary["max_drop"] == pytest.approx(0.5)
    assert summary["collapsed"] == pytest.approx(0.5)  # only seed 0 fell more than 0.1


def test_columns_use_only_the_scored_stretch() -> None:
    # Seed 1 stopped at step 2000, so both seeds are scored there: seed 0's later collapse
    # (and its later best) are outside the scored stretch.
    curves = {("td3", 0): [0, 50, 60, 100, 0], ("td3", 1): [0, 20, 30]}
    frame = evaluations(curves)
    stability = run_stability(frame, final_scores(frame, NORMALIZE), NORMALIZE)
    first = stability[stability["seed"] == 0].iloc[0]
    assert first["step"] == 2000
    assert first["final"] == pytest.approx(0.6)
    assert first["best"] == pytest.approx(0.6)
    assert first["drop"] == pytest.approx(0.0)
    assert first["last_fifth"] == pytest.approx(0.6)  # ceil(0.2 * 3) = 1 evaluation


def test_task_without_scale_is_left_out_of_the_summary() -> None:
    flat = Normalizer(
        random={ENV: 100.0},
        reference={ENV: 100.0},
        source={ENV: "best run here"},
        random_episodes={ENV: 100},
        label={ENV: "best run here"},
    )
    frame = evaluations({("sac", 0): [100, 100]})
    stability = run_stability(frame, final_scores(frame, flat), flat)
    assert np.isnan(stability["drop"].iloc[0])
    assert algorithm_summary(stability).empty


def test_evaluations_before_the_first_update_do_not_count_as_best() -> None:
    # The untrained policy scores 0.8 at steps 0-2000; learning starts at 2000 and the run
    # peaks at 0.5 before it ends at 0.3.
    frame = evaluations({("ddpg", 0): [80, 80, 80, 50, 30]})
    scores = final_scores(frame, NORMALIZE)
    stability = run_stability(frame, scores, NORMALIZE, {("ddpg", ENV, 0): 2000})
    assert stability["best"].iloc[0] == pytest.approx(0.5)
    assert stability["drop"].iloc[0] == pytest.approx(0.2)
    # Without learning_starts every evaluation counts.
    assert run_stability(frame, scores, NORMALIZE)["drop"].iloc[0] == pytest.approx(0.5)

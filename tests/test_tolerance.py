"""The tolerance reward primitive against its published definition."""

import itertools
import math

import numpy as np
import pytest

from ddpg_envs.core.rewards import SIGMOIDS, Tolerance, tolerance

ZERO_AT_MARGIN = ("cosine", "linear", "quadratic")


@pytest.mark.parametrize("sigmoid", SIGMOIDS)
def test_one_inside_bounds_and_value_at_margin(sigmoid):
    bounds, margin = (-1.0, 2.0), 0.5
    for x in (-1.0, 0.0, 2.0):
        assert tolerance(x, bounds, margin, sigmoid) == 1.0
    for x in (-1.5, 2.5):  # exactly one margin outside either bound
        assert tolerance(x, bounds, margin, sigmoid, value_at_margin=0.1) == pytest.approx(0.1)


@pytest.mark.parametrize("sigmoid", SIGMOIDS)
def test_decays_monotonically_outside(sigmoid):
    distances = np.linspace(0.0, 3.0, 31)
    values = [tolerance(float(d), (0.0, 0.0), 1.0, sigmoid) for d in distances]
    assert values[0] == 1.0
    assert all(a >= b for a, b in itertools.pairwise(values))
    assert all(0.0 <= v <= 1.0 for v in values)


def test_gaussian_matches_hand_computed_formula():
    # value_at_margin 0.1 at distance 1: exp(-0.5 (d s)^2) with s = sqrt(-2 ln 0.1)
    scale = math.sqrt(-2.0 * math.log(0.1))
    for d in (0.3, 1.0, 1.7):
        expected = math.exp(-0.5 * (d * scale) ** 2)
        assert tolerance(2.0 + d * 4.0, (0.0, 2.0), margin=4.0) == pytest.approx(expected)


@pytest.mark.parametrize("sigmoid", ZERO_AT_MARGIN)
def test_zero_at_margin_shapes_reach_zero(sigmoid):
    assert tolerance(1.0, margin=1.0, sigmoid=sigmoid, value_at_margin=0.0) == 0.0
    assert tolerance(5.0, margin=1.0, sigmoid=sigmoid, value_at_margin=0.0) == 0.0
    # quadratic with value_at_margin 0: 1 - d^2 (the cartpole control cost)
    if sigmoid == "quadratic":
        assert tolerance(0.5, margin=1.0, sigmoid=sigmoid, value_at_margin=0.0) == 0.75


def test_margin_zero_is_the_indicator_of_the_bounds():
    assert tolerance(0.1, (0.0, 0.25)) == 1.0
    assert tolerance(0.26, (0.0, 0.25)) == 0.0
    np.testing.assert_array_equal(tolerance(np.array([-1.0, 0.1, 0.3]), (0.0, 0.25)), [0, 1, 0])


@pytest.mark.parametrize("sigmoid", SIGMOIDS)
def test_arrays_match_scalars(sigmoid):
    xs = np.array([[-3.0, -1.2, -1.0], [0.0, 2.2, 4.0]])
    expected = [[tolerance(float(x), (-1.0, 2.0), 1.5, sigmoid) for x in row] for row in xs]
    np.testing.assert_allclose(tolerance(xs, (-1.0, 2.0), 1.5, sigmoid), expected)


def test_one_sided_infinite_bounds():
    assert tolerance(1e9, (1.2, math.inf), margin=0.6) == 1.0
    assert tolerance(0.6, (1.2, math.inf), margin=0.6) == pytest.approx(0.1)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"bounds": (1.0, 0.0)}, "lower bound"),
        ({"margin": -1.0}, "margin"),
        ({"sigmoid": "nope"}, "unknown sigmoid"),
        ({"margin": 1.0, "value_at_margin": 0.0}, "value_at_margin"),
        ({"margin": 1.0, "value_at_margin": 1.0, "sigmoid": "linear"}, "value_at_margin"),
    ],
)
def test_bad_arguments_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        tolerance(0.5, **kwargs)


@pytest.mark.parametrize("sigmoid", SIGMOIDS)
def test_fixed_parameter_tolerance_equals_the_function(sigmoid):
    fixed = Tolerance((-0.5, 1.0), margin=2.0, sigmoid=sigmoid, value_at_margin=0.3)
    for x in np.linspace(-6.0, 6.0, 49):
        assert fixed(float(x)) == pytest.approx(tolerance(float(x), (-0.5, 1.0), 2.0, sigmoid, 0.3))
    with pytest.raises(ValueError, match="margin"):
        Tolerance(margin=-1.0)

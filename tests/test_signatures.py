"""The one walker of constructor signatures (ddpg_sb3.signatures): the keys the zoo checker
accepts and the env_kwargs the harness treats as the registered env."""

from __future__ import annotations

from ddpg_sb3.signatures import builds_registered_env, env_parameters, parameters
from ddpg_sb3.zoo.algos import register

register()


class _Base:
    def __init__(self, a: int = 1, b: float = 2.0) -> None: ...


class _Child(_Base):
    def __init__(self, c: str = "x", **kwargs) -> None:
        super().__init__(**kwargs)


def test_a_class_follows_kwargs_into_its_bases() -> None:
    found = parameters(_Child, skip={"self"})
    assert set(found.types) == {"c", "a", "b"} and found.types["a"] is int
    assert found.defaults == {"c": "x", "a": 1, "b": 2.0}
    assert not found.open_ended and found.unknown("d") and not found.unknown("a")


def test_a_wrapper_id_merges_the_wrapped_ids_parameters_and_registered_kwargs() -> None:
    pixels = env_parameters("ddpg_envs/FixedReacherPixels-v0")
    assert pixels.defaults["env_id"] == "ddpg_envs/FixedReacher-v0"
    assert pixels.defaults["repeat"] == 3
    assert pixels.defaults["random_target"] is False  # the wrapped id's registered kwargs
    # JengaPlaceEnv(reward_type, distance_threshold, **kwargs) passes the rest to JengaEnv.
    place = env_parameters("ddpg_envs/JengaPlace-v0")
    assert {"reward_type", "distance_threshold", "joint_noise", "time_step"} <= set(place.types)


def test_env_kwargs_that_repeat_the_registered_values_build_the_registered_env() -> None:
    arm = "ddpg_envs/ArmReacher-v0"
    assert builds_registered_env(arm, None) and builds_registered_env(arm, {})
    assert builds_registered_env(arm, {"goal_radius": 0.2})  # the default, pinned
    assert not builds_registered_env(arm, {"goal_radius": 0.1})
    assert not builds_registered_env(arm, {"no_such_argument": 1})
    # a registered kwarg of the id, not the constructor's default, is the registered value
    assert builds_registered_env("ddpg_envs/FixedReacher-v0", {"random_target": False})
    assert not builds_registered_env("ddpg_envs/FixedReacher-v0", {"random_target": True})

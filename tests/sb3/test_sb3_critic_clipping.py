"""``PaperDDPG(critic_max_grad_norm=...)``: the critic's gradients reach its optimizer with a
total norm of at most the limit (I. Masmitja's 20-arm Reacher recipe clips at 1), in both
update paths; the default None leaves them as the loss gave them."""

from __future__ import annotations

import pytest
import torch as th
from sb3_helpers import make_pendulum

from ddpg_sb3.stacked import AdamGroup, clip_grad_norm

LEARNING_STARTS, STEPS = 100, 110  # 10 updates, each recorded below


def _critic_gradients_module_path(model) -> list[list[th.Tensor]]:
    """The critic's ``.grad`` tensors as its optimizer's ``step`` sees them, per update."""
    seen: list[list[th.Tensor]] = []
    optimizer = model.critic.optimizer
    step = optimizer.step

    def recording_step(*args, **kwargs):
        seen.append([p.grad.clone() for p in model.critic.parameters()])
        return step(*args, **kwargs)

    optimizer.step = recording_step
    return seen


def _norm(grads: list[th.Tensor]) -> float:
    return float(th.linalg.vector_norm(th.cat([g.flatten() for g in grads])))


def test_module_path_clips_the_critic_gradients_to_the_limit():
    runs = {}
    for limit in (None, 1.0):
        model = make_pendulum(
            learning_starts=LEARNING_STARTS, fast_update=False, critic_max_grad_norm=limit
        )
        runs[limit] = (model, _critic_gradients_module_path(model))
        model.learn(STEPS)
    (unclipped, raw), (clipped, cut) = runs[None], runs[1.0]
    assert clipped.critic_max_grad_norm == 1.0
    assert unclipped.critic_max_grad_norm is None and len(raw) == len(cut) == 10
    # Pendulum's early TD errors are large: unclipped norms well above 1 ...
    assert min(_norm(g) for g in raw) > 2.0
    # ... clipped ones at the limit (float32 rounding and clip_grad_norm_'s 1e-6 aside).
    assert all(_norm(g) <= 1.0 + 1e-4 for g in cut)
    assert _norm(cut[0]) == pytest.approx(1.0, abs=1e-4)
    # The first update starts from the same weights and minibatch: the same direction, scaled.
    scale = 1.0 / (_norm(raw[0]) + 1e-6)
    for mine, theirs in zip(cut[0], raw[0], strict=True):
        assert th.allclose(mine, theirs * scale, rtol=1e-4, atol=1e-7)


def test_fast_path_clips_the_gradients_its_adam_step_gets(monkeypatch: pytest.MonkeyPatch):
    model = make_pendulum(learning_starts=LEARNING_STARTS, critic_max_grad_norm=1.0)
    assert model._stacked is not None
    critic_params = {id(p) for p in model.critic.parameters()}
    seen: list[float] = []
    step = AdamGroup.step

    def recording_step(self, grads):
        if id(self.params[0]) in critic_params:
            seen.append(_norm([grads[i] for i in self.indices]))
        return step(self, grads)

    monkeypatch.setattr(AdamGroup, "step", recording_step)
    model.learn(STEPS)
    assert len(seen) == 10 * len(model.critic.optimizer.param_groups)
    assert max(seen) <= 1.0 + 1e-4


def test_default_leaves_gradients_alone_and_bad_limits_are_refused():
    model = make_pendulum()
    assert model.critic_max_grad_norm is None
    assert model._stacked is not None and model._stacked.settings.critic_max_grad_norm is None
    for bad in (0.0, -1.0):
        with pytest.raises(ValueError, match="critic_max_grad_norm"):
            make_pendulum(critic_max_grad_norm=bad)


def test_clip_grad_norm_matches_torch_and_clips_stacked_agents_one_by_one():
    th.manual_seed(0)
    shapes = [(5, 3), (5,), (2, 5)]
    grads = [th.randn(shape) * 3 for shape in shapes]
    params = [th.zeros(shape, requires_grad=True) for shape in shapes]
    for p, g in zip(params, grads, strict=True):
        p.grad = g.clone()
    th.nn.utils.clip_grad_norm_(params, 0.5)
    mine = [g.clone() for g in grads]
    clip_grad_norm(mine, 0.5, stacked=False)
    for p, g in zip(params, mine, strict=True):
        assert th.equal(p.grad, g)  # the same calls: bitwise

    # K = 3 agents stacked: agent 0's gradients are small (left alone), the others clipped.
    stacked = [th.randn(3, *shape) for shape in shapes]
    for g in stacked:
        g[0] *= 1e-3
    expected = []
    for k in range(3):
        own = [g[k].clone() for g in stacked]
        clip_grad_norm(own, 0.5, stacked=False)
        expected.append(own)
    clip_grad_norm(stacked, 0.5, stacked=True)
    for k in range(3):
        assert _norm([g[k] for g in stacked]) <= 0.5 + 1e-6
        for g, e in zip(stacked, expected[k], strict=True):
            assert th.allclose(g[k], e, rtol=1e-6, atol=1e-8)
    assert _norm([g[0] for g in stacked]) < 0.5  # not scaled up


def _targets_seen(model, monkeypatch) -> list[th.Tensor]:
    """The TD targets the module path's critic loss regresses on, per update."""
    import ddpg_sb3.ddpg as ddpg_module

    seen: list[th.Tensor] = []
    mse = ddpg_module.F.mse_loss

    def recording_mse(prediction, target, *args, **kwargs):
        seen.append(target.detach().clone())
        return mse(prediction, target, *args, **kwargs)

    monkeypatch.setattr(ddpg_module.F, "mse_loss", recording_mse)
    return seen


def test_target_q_bounds_clip_the_td_target_in_reward_units(monkeypatch):
    # Pendulum's rewards are in [-16.3, 0]: most early targets are below -1
    model = make_pendulum(
        learning_starts=LEARNING_STARTS,
        fast_update=False,
        target_q_bounds=(-2.0, -1.0),
        reward_scale=0.5,
    )
    seen = _targets_seen(model, monkeypatch)
    model.learn(STEPS)
    targets = th.cat(seen)
    assert len(seen) == STEPS - LEARNING_STARTS
    assert targets.min() >= -1.0 and targets.max() <= -0.5  # 0.5 x (-2, -1)
    assert (targets == -1.0).any()  # the bound is reached, not just respected

    unbounded = make_pendulum(learning_starts=LEARNING_STARTS, fast_update=False)
    seen = _targets_seen(unbounded, monkeypatch)
    unbounded.learn(STEPS)
    assert th.cat(seen).min() < -2.0


@pytest.mark.parametrize("bounds", [(1.0, 0.0), (0.0,), (0.0, 0.0)])
def test_target_q_bounds_must_be_an_increasing_pair(bounds):
    with pytest.raises(ValueError, match="target_q_bounds"):
        make_pendulum(target_q_bounds=bounds)

"""``MultiSeedDDPG``: K agents in lockstep with stacked networks equal K single ``PaperDDPG``s,
update for update and run for run (to float32 rounding), and each is an ordinary PaperDDPG."""

from __future__ import annotations

import numpy as np
import pytest
import torch as th
from sb3_helpers import make_reach_target
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy

from ddpg_sb3 import PaperDDPG
from ddpg_sb3.multiseed import MultiSeedDDPG, make_eval_env, train_seeds

ENV = "Pendulum-v1"
SEEDS = (0, 1, 2)
# Float32 rounding: a stacked update sums in other orders (bmm instead of mm, one batch norm
# over K * C channels) than a single one. Almost every value agrees to a few ulp of values of
# order 1 (1e-6); Adam then normalizes each gradient element by its magnitude, so an element
# that is a sum of cancelling terms, whose rounding error is comparable to itself, can take a
# visibly different step: at most a small fraction of an Adam step (the critic's lr is 1e-3;
# measured: 3e-6), the oracle test's 1e-5.
ULP_TOLERANCE, ADAM_STEP_TOLERANCE = 1e-6, 1e-5


def _state(model: PaperDDPG) -> dict[str, th.Tensor]:
    """Weights, batch-norm statistics and counters of all four networks, and the Adam states."""
    state = {f"policy.{k}": v for k, v in model.policy.state_dict().items()}
    for name in ("actor", "critic"):
        optimizer = getattr(model, name).optimizer
        for index, values in optimizer.state_dict()["state"].items():
            for key, value in values.items():
                state[f"{name}.optimizer.{index}.{key}"] = value
    return state


def _differences(a: PaperDDPG, b: PaperDDPG, optimizers: bool = True) -> th.Tensor:
    """Absolute differences of every value of :func:`_state` (optimizer states optional)."""
    mine, theirs = _state(a), _state(b)
    if not optimizers:
        mine = {k: v for k, v in mine.items() if k.startswith("policy.")}
        theirs = {k: v for k, v in theirs.items() if k.startswith("policy.")}
    assert mine.keys() == theirs.keys()
    keys = list(mine)
    return th.cat([(mine[k].double() - theirs[k].double()).abs().flatten() for k in keys])


def _max_difference(a: PaperDDPG, b: PaperDDPG, optimizers: bool = True) -> float:
    return _differences(a, b, optimizers).max().item()


def _stacked(batches, name: str) -> th.Tensor:
    """One field of K single minibatches, (B, features) each, as the stacked (K, features, B)."""
    return th.stack([getattr(b, name).float().flatten(1).T for b in batches]).contiguous()


@pytest.mark.parametrize(
    "options",
    [
        dict(),
        dict(target_batch_norm="copy"),
        dict(target_batch_norm="polyak", actor_loss_batch_norm="running"),
        dict(target_network=False),
        dict(recipe="paper-strict", reward_scale=0.1),
        dict(policy_kwargs=dict(batch_norm=False)),
        dict(policy_kwargs=dict(batch_norm=False, layer_norm=True)),
        dict(critic_max_grad_norm=1.0),
        dict(actor_pre_tanh_l2=0.01),
        dict(actor_action_l2=1.0),
    ],
    ids=str,
)
def test_one_stacked_update_equals_k_single_updates(options):
    # Uniform warm-up: the same transitions as the single runs, bit for bit (no network acts).
    kwargs = dict(buffer_size=1000, learning_starts=10**9, warmup="uniform", **options)
    singles = [PaperDDPG("PaperMlpPolicy", ENV, seed=s, **kwargs).learn(200) for s in SEEDS]
    trainer = MultiSeedDDPG.make(ENV, SEEDS, **kwargs).learn(200)
    # The same collected transitions and initial weights, bit for bit (no update yet).
    for single, agent in zip(singles, trainer.agents, strict=True):
        assert np.array_equal(single.replay_buffer.actions, agent.replay_buffer.actions)
        assert _max_difference(single, agent, optimizers=False) == 0.0

    th.manual_seed(1)
    batches = [single.replay_buffer.sample(64) for single in singles]
    # Targets that differ from the online networks, so that the soft update shows.
    noise = [0.01 * th.randn_like(p) for p in singles[0].actor_target.parameters()]
    for k, single in enumerate(singles):
        with th.no_grad():
            for p, n in zip(single.actor_target.parameters(), noise, strict=True):
                p.add_(n * (k + 1))
            for p, n in zip(trainer.update.actor_target.params, noise, strict=True):
                p[k].add_(n * (k + 1))
        single.replay_buffer.sample = lambda batch_size, env=None, b=batches[k]: b
        single.train(gradient_steps=1, batch_size=64)
    trainer.update.step(
        _stacked(batches, "observations"),
        _stacked(batches, "actions"),
        _stacked(batches, "next_observations"),
        _stacked(batches, "rewards"),
        _stacked(batches, "dones"),
        trainer.agents[0].gamma,
        trainer.critic_optim,
        trainer.actor_optim,
    )
    trainer.sync()
    for single, agent in zip(singles, trainer.agents, strict=True):
        differences = _differences(single, agent)
        assert differences.max() < ADAM_STEP_TOLERANCE
        assert (differences > ULP_TOLERANCE).double().mean() < 1e-3
    # ... both far below what one update moves (the critic's output layer).
    start = PaperDDPG("PaperMlpPolicy", ENV, seed=SEEDS[0], **kwargs)
    moved = (singles[0].critic.q_net[-1].weight - start.critic.q_net[-1].weight).abs().max()
    assert moved > 50 * ADAM_STEP_TOLERANCE


def test_k_agents_trained_together_match_single_runs():
    """Warm-up transitions are the same bit for bit (uniform warm-up: no network involved), then
    20 updates each: the agents end within 1e-5 of the single runs, the scale at which a single
    run moves when its initial weights are nudged by one ulp (measured here too)."""
    kwargs = dict(buffer_size=1000, learning_starts=100, warmup="uniform")
    steps = 120
    trainer = MultiSeedDDPG.make(ENV, (0, 1), **kwargs).learn(steps)
    singles = [PaperDDPG("PaperMlpPolicy", ENV, seed=s, **kwargs).learn(steps) for s in (0, 1)]
    for single, agent in zip(singles, trainer.agents, strict=True):
        assert agent.num_timesteps == single.num_timesteps == steps
        assert agent._n_updates == single._n_updates == steps - 100
        assert np.array_equal(agent.replay_buffer.actions[:100], single.replay_buffer.actions[:100])
        assert _max_difference(single, agent) < 1e-5

    nudged = PaperDDPG("PaperMlpPolicy", ENV, seed=0, **kwargs)
    with th.no_grad():
        for p in nudged.policy.parameters():
            p.copy_(th.nextafter(p, th.full_like(p, np.inf)))
    nudged.learn(steps)
    assert 1e-7 < _max_difference(singles[0], nudged) < 1e-5


def test_agents_save_load_and_evaluate_like_any_paper_ddpg(tmp_path):
    result = train_seeds(
        make_reach_target,
        seeds=[3, 4],
        total_steps=60,
        eval_every=25,
        eval_episodes=2,
        save_dir=tmp_path,
        buffer_size=500,
        learning_starts=20,
        batch_size=16,
    )
    steps = sorted({row["step"] for row in result.evaluations})
    assert steps == [0, 25, 50, 60]
    assert {row["seed"] for row in result.evaluations} == {3, 4}
    assert all(row["episodes"] == 2 and row["episode_length"] == 20 for row in result.evaluations)
    for seed, path in result.models.items():
        assert path == tmp_path / f"seed_{seed}.zip"
        loaded = PaperDDPG.load(path)
        agent = result.trainer.agents[result.trainer.seeds.index(seed)]
        assert loaded.num_timesteps == 60 and loaded._n_updates == 40
        for key, value in agent.policy.state_dict().items():
            assert th.equal(loaded.policy.state_dict()[key], value), key
        # The loaded model reproduces its last evaluation: deterministic episodes on a fresh
        # env seeded with the eval seed (seed + 10_000), as the harness evaluates.
        env = make_eval_env(make_reach_target)
        env.seed(seed + 10_000)
        returns, _ = evaluate_policy(
            loaded, env, n_eval_episodes=2, deterministic=True, return_episode_rewards=True
        )
        (last,) = [r for r in result.evaluations if r["seed"] == seed and r["step"] == 60]
        assert last["return"] == pytest.approx(float(np.mean(returns)), abs=1e-9)
    # The two agents are independent: different seeds, different weights.
    a, b = result.trainer.agents
    assert not th.equal(a.actor.mu[0].weight, b.actor.mu[0].weight)


def test_callback_per_eval_can_stop_training():
    seen = []

    def callback(rows):
        seen.append([r["step"] for r in rows])
        return len(seen) < 2

    result = train_seeds(
        make_reach_target,
        seeds=[0],
        total_steps=100,
        eval_every=30,
        eval_episodes=1,
        callback_per_eval=callback,
        buffer_size=200,
        learning_starts=10,
        batch_size=8,
    )
    assert seen == [[0], [30]]
    assert result.trainer.num_timesteps == 30
    assert result.models == {}


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="distinct"):
        MultiSeedDDPG.make(ENV, [1, 1])
    with pytest.raises(ValueError, match="empty"):
        MultiSeedDDPG.make(ENV, [])
    with pytest.raises(TypeError, match="seed"):
        MultiSeedDDPG.make(ENV, [0], seed=3)
    with pytest.raises(ValueError, match="envs per agent"):
        MultiSeedDDPG([PaperDDPG("PaperMlpPolicy", make_vec_env(ENV, n_envs=2), seed=0)])
    agents = [
        PaperDDPG("PaperMlpPolicy", ENV, seed=0, buffer_size=100),
        PaperDDPG("PaperMlpPolicy", ENV, seed=1, buffer_size=100, tau=0.01),
    ]
    with pytest.raises(ValueError, match="differ in \\['tau'\\]"):
        MultiSeedDDPG(agents)
    with pytest.raises(ValueError, match="eval_every"):
        train_seeds(ENV, [0], total_steps=10, eval_every=0, eval_episodes=1)


def test_the_stacked_tensors_live_on_the_agents_device():
    """Nothing assumes a CPU: every stacked tensor, Adam state and minibatch is on the device the
    agents were given (here ``"cpu"``, named explicitly; ``"cuda"`` takes the same code)."""
    trainer = MultiSeedDDPG.make(ENV, (0, 1), device="cpu", buffer_size=200, learning_starts=20)
    trainer.learn(30)
    device = trainer.agents[0].device
    assert trainer.device == device == th.device("cpu")
    update = trainer.update
    tensors = [
        t
        for network in (update.actor, update.critic, update.actor_target, update.critic_target)
        for field in ("params", "means", "variances", "counters")
        for t in getattr(network, field)
    ]
    for group in (*trainer.actor_optim, *trainer.critic_optim):
        tensors += [*group.params, *group.exp_avgs, *group.exp_avg_sqs]
    tensors += list(trainer._batch(8))
    assert tensors and all(t.device == device for t in tensors)
    assert all(t.shape[0] == 2 for t in tensors)


def test_agents_without_their_own_fast_update_are_trained_stacked():
    """``fast_update=False`` is the agents' own update; the lockstep trainer stacks them anyway
    and trains them like the default agents."""
    kwargs = dict(buffer_size=200, learning_starts=20, warmup="uniform")
    default = MultiSeedDDPG.make(ENV, (0, 1), **kwargs).learn(30)
    module_path = MultiSeedDDPG.make(ENV, (0, 1), fast_update=False, **kwargs).learn(30)
    for a, b in zip(default.agents, module_path.agents, strict=True):
        assert b._stacked is None and b._n_updates == a._n_updates == 10
        assert _max_difference(a, b) == 0.0


def test_unsupported_networks_are_refused():
    with pytest.raises(ValueError, match=r"MultiSeedDDPG does not support.*needs Adam, got SGD"):
        MultiSeedDDPG.make(ENV, [0], policy_kwargs=dict(optimizer_class=th.optim.SGD))

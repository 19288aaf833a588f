"""K seeds of ``PaperDDPG`` trained in lockstep in one process (:class:`MultiSeedDDPG`), and
:func:`train_seeds`, one call that trains, evaluates and saves them.

The paper reports 5 seeds per task. Trained one by one (or one process each), every seed pays
the per-step overhead of acting, sampling and updating small networks on its own; here the K
agents' networks are stacked (each parameter one tensor with a leading K dimension,
``ddpg_sb3.stacked``), so each gradient step and each action of all K agents is one set of
``torch`` calls.

What the K agents share: the process and its torch calls, one set of ``PaperDDPG`` keyword
arguments (hyper-parameters, networks, optimizer settings), the step counter (they step in
lockstep), and the device. What each agent has of its own, as K separate ``PaperDDPG`` runs
would: its env (and its reset seeds), replay buffer, action-noise process, random streams
(replay sampling and noise draw from the agent's own ``numpy.random.RandomState``, started from
the state NumPy's global generator has right after the agent was built with its seed, which is
the state a single run draws from; warm-up actions from the agent's action space), network
initialization (its seed), Adam state, batch-norm statistics and evaluation env. Trained
together, the agents match K single runs up to float32 rounding (batched products sum in
another order; tested), not bit for bit.

Each agent is an ordinary ``PaperDDPG`` (``trainer.agents``): after :meth:`MultiSeedDDPG.sync`
(done by ``learn``, ``evaluate`` and ``save``) it holds its trained weights, statistics and
optimizer state, and saves, loads, evaluates and records video like any other.

Supported: ``PaperMlpPolicy`` networks with Adam, one env per agent, SB3's ``ReplayBuffer``
without ``optimize_memory_usage``, OU, Gaussian or no action noise, ``train_freq`` in steps.
Anything else raises a ``ValueError`` naming it.

Speed on a CPU: the stacked update saves the per-call overhead (Python, dispatch, autograd
bookkeeping) but not the work, which K agents multiply by K: the matrix products, and Adam,
batch norm and the soft update, which stream every parameter and statistic through memory.
Measured on a busy 2-core machine (``benchmarks/results/train_throughput.md``): K=5 gives each
seed about 1.35x the throughput of a seed trained alone (a lockstep step of all five takes about
3.6x one seed's step). The stacking should pay most where per-call overhead dominates, as on a
GPU (``device="cuda"``; not measured yet).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.noise import (
    ActionNoise,
    NormalActionNoise,
    OrnsteinUhlenbeckActionNoise,
)
from stable_baselines3.common.type_aliases import TrainFrequencyUnit
from stable_baselines3.common.utils import update_learning_rate
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv

from ddpg_sb3.ddpg import PaperDDPG
from ddpg_sb3.stacked import (
    AdamGroup,
    NetworkTensors,
    StackedUpdate,
    UnsupportedNetwork,
    UpdateSettings,
    adam_state,
    check_adam,
    network_plan,
)

EnvSource = str | Callable[[], gym.Env]
EVAL_SEED_OFFSET = 10_000
"""Default evaluation seed of agent ``seed``: ``seed + EVAL_SEED_OFFSET``, the harness's."""

_NETWORKS = ("actor", "critic", "actor_target", "critic_target")


def _make_env(env: EnvSource) -> gym.Env:
    return gym.make(env) if isinstance(env, str) else env()


def make_eval_env(env: EnvSource) -> VecEnv:
    """An evaluation env of its own: the env in a ``Monitor`` (episode returns, as
    ``evaluate_policy`` expects) and a ``DummyVecEnv``, apart from every training env."""
    return DummyVecEnv([lambda: Monitor(_make_env(env))])


def _draw_noise(noise: ActionNoise, rng: np.random.RandomState) -> np.ndarray:
    """``noise()`` as SB3 computes it, drawing from ``rng`` instead of NumPy's global generator
    (the same numbers as a single run's ``noise()`` when ``rng`` is in the same state)."""
    if isinstance(noise, OrnsteinUhlenbeckActionNoise):
        value = (
            noise.noise_prev
            + noise._theta * (noise._mu - noise.noise_prev) * noise._dt
            + noise._sigma * np.sqrt(noise._dt) * rng.normal(size=noise._mu.shape)
        )
        noise.noise_prev = value
        return value.astype(noise._dtype)
    assert isinstance(noise, NormalActionNoise)
    return rng.normal(noise._mu, noise._sigma).astype(noise._dtype)


def _check_agent(agent: PaperDDPG) -> None:
    """Raise a ``ValueError`` for what the lockstep trainer does not implement."""

    def refuse(what: str) -> None:
        raise ValueError(f"MultiSeedDDPG does not support {what}")

    # The networks and optimizers ddpg_sb3.stacked implements (whatever fast_update says: the
    # agents' own update is not used here).
    try:
        check_adam(agent.actor.optimizer)
        check_adam(agent.critic.optimizer)
        network_plan(agent.actor)
        network_plan(agent.critic)
    except UnsupportedNetwork as error:
        refuse(f"these networks or optimizers: {error}")
    if agent.n_envs != 1:
        refuse(f"{agent.n_envs} envs per agent (one env each)")
    if agent.get_vec_normalize_env() is not None:
        refuse("VecNormalize")
    if type(agent.replay_buffer) is not ReplayBuffer or agent.optimize_memory_usage:
        refuse(f"replay buffer {type(agent.replay_buffer).__name__} (SB3's ReplayBuffer only)")
    if agent.train_freq.unit != TrainFrequencyUnit.STEP:  # type: ignore[union-attr]
        refuse("train_freq in episodes (steps only)")
    noise = agent.action_noise
    if noise is not None and type(noise) not in (OrnsteinUhlenbeckActionNoise, NormalActionNoise):
        refuse(f"action noise {type(noise).__name__} (OU, Gaussian or none)")


def _stack(tensors: Sequence[th.Tensor], requires_grad: bool) -> th.Tensor:
    with th.no_grad():
        stacked = th.stack([t.detach() for t in tensors]).contiguous()
    return stacked.requires_grad_(requires_grad)


def _stack_network(networks: Sequence[th.nn.Module], trainable: bool) -> NetworkTensors:
    parts = [NetworkTensors.of(network) for network in networks]
    return NetworkTensors(
        params=[
            _stack([p.params[i] for p in parts], trainable) for i in range(len(parts[0].params))
        ],
        means=[_stack([p.means[i] for p in parts], False) for i in range(len(parts[0].means))],
        variances=[
            _stack([p.variances[i] for p in parts], False) for i in range(len(parts[0].variances))
        ],
        counters=[
            _stack([p.counters[i] for p in parts], False) for i in range(len(parts[0].counters))
        ],
    )


def _stack_adam(
    optimizers: Sequence[th.optim.Optimizer], network: NetworkTensors, params: Sequence[th.Tensor]
) -> list[AdamGroup]:
    """The K optimizers' groups over the stacked parameters, with stacked states. ``params`` is
    agent 0's parameter list (to find each group's positions)."""
    position = {id(p): i for i, p in enumerate(params)}
    groups = []
    for g, group in enumerate(optimizers[0].param_groups):
        for other in optimizers[1:]:
            theirs = other.param_groups[g]
            differing = [key for key in group if key != "params" and theirs[key] != group[key]]
            if differing:
                raise ValueError(f"the agents' optimizers differ in {differing}")
        indices = [position[id(p)] for p in group["params"]]
        states = [
            [adam_state(opt, opt.param_groups[g]["params"][j], group) for opt in optimizers]
            for j in range(len(indices))
        ]
        steps = {float(s["step"]) for per_param in states for s in per_param}
        if len(steps) != 1:
            raise ValueError(f"the agents' optimizers have taken different step counts {steps}")
        groups.append(
            AdamGroup(
                indices=indices,
                params=[network.params[i] for i in indices],
                exp_avgs=[_stack([s["exp_avg"] for s in per], False) for per in states],
                exp_avg_sqs=[_stack([s["exp_avg_sq"] for s in per], False) for per in states],
                steps=[per[0]["step"].detach().clone() for per in states],
                hyper={key: group[key] for key in AdamGroup.HYPER},
            )
        )
    return groups


class MultiSeedDDPG:
    """K ``PaperDDPG`` agents trained in lockstep, their networks stacked (see the module
    docstring for what is shared and what is not).

    Build it with :meth:`make` (one agent per seed, from an env id or factory) or from agents
    you built (they must agree in everything but their seed, env and state). ``learn`` then
    steps every agent's env once per step, trains all of them with one stacked update per
    gradient step, and leaves the agents synced.

    :param agents: the agents, e.g. ``[PaperDDPG("PaperMlpPolicy", env, seed=s) for s in ...]``
    :param random_states: each agent's NumPy stream for replay sampling and noise; default: the
        global generator's state seeded with the agent's seed (``np.random.seed(seed)``), what a
        single ``PaperDDPG(seed=seed).learn()`` draws from. :meth:`make` captures it right after
        building each agent instead (the same unless something drew from it in between).
    """

    def __init__(
        self,
        agents: Sequence[PaperDDPG],
        random_states: Sequence[np.random.RandomState] | None = None,
    ) -> None:
        if not agents:
            raise ValueError("MultiSeedDDPG needs at least one agent")
        for agent in agents:
            if not isinstance(agent, PaperDDPG):
                raise TypeError(f"agents must be PaperDDPG, got {type(agent).__name__}")
            _check_agent(agent)
        if random_states is None:
            random_states = [np.random.RandomState(agent.seed) for agent in agents]
        if len(random_states) != len(agents):
            raise ValueError(f"{len(random_states)} random states for {len(agents)} agents")
        self.agents = list(agents)
        self.random_states = list(random_states)
        self._check_same_settings()
        first = self.agents[0]
        self.k = len(self.agents)
        self.device = first.device
        trainable = {"actor": True, "critic": True, "actor_target": False, "critic_target": False}
        stacked = {
            name: _stack_network([getattr(a, name) for a in self.agents], trainable[name])
            for name in _NETWORKS
        }
        self.update = StackedUpdate(
            network_plan(first.actor),
            network_plan(first.critic),
            stacked["actor"],
            stacked["critic"],
            stacked["actor_target"],
            stacked["critic_target"],
            UpdateSettings.of(first),
            stacked=True,
        )
        self.actor_optim = _stack_adam(
            [a.actor.optimizer for a in self.agents],
            stacked["actor"],
            list(first.actor.parameters()),
        )
        self.critic_optim = _stack_adam(
            [a.critic.optimizer for a in self.agents],
            stacked["critic"],
            list(first.critic.parameters()),
        )
        self.last_losses: tuple[th.Tensor, th.Tensor] | None = None
        self._buffers_of_batch: dict[str, np.ndarray] = {}

    @classmethod
    def make(
        cls,
        env: EnvSource,
        seeds: Sequence[int],
        policy: str | type = "PaperMlpPolicy",
        **paper_ddpg_kwargs: Any,
    ) -> MultiSeedDDPG:
        """One ``PaperDDPG(policy, env, seed=seed, **paper_ddpg_kwargs)`` per seed, each with
        its own env from ``env`` (an id for ``gym.make``, or a factory)."""
        seeds = [int(s) for s in seeds]
        if not seeds:
            raise ValueError("seeds must not be empty")
        if len(set(seeds)) != len(seeds):
            raise ValueError(f"seeds must be distinct, got {seeds}")
        for key in ("seed", "env"):
            if key in paper_ddpg_kwargs:
                raise TypeError(f"pass {key} through make()'s own arguments")
        agents, states = [], []
        for seed in seeds:
            # An id goes to PaperDDPG as an id, as a single run gets it (same wrappers).
            source = env if isinstance(env, str) else env()
            agents.append(PaperDDPG(policy, source, seed=seed, **paper_ddpg_kwargs))
            # The global stream as the agent's seeding left it: what its single run draws from.
            state = np.random.RandomState()
            state.set_state(np.random.get_state())  # noqa: NPY002  (SB3 draws from it)
            states.append(state)
        return cls(agents, states)

    @property
    def seeds(self) -> list[int]:
        return [int(agent.seed) for agent in self.agents]  # type: ignore[arg-type]

    @property
    def num_timesteps(self) -> int:
        return self.agents[0].num_timesteps

    def _check_same_settings(self) -> None:
        """The agents must agree in every setting that the shared calls use."""
        keys = (
            "learning_starts",
            "batch_size",
            "gradient_steps",
            "gamma",
            "tau",
            "reward_scale",
            "target_network",
            "target_batch_norm",
            "actor_loss_batch_norm",
            "critic_max_grad_norm",
            "target_q_bounds",
            "actor_pre_tanh_l2",
            "actor_action_l2",
            "warmup",
            "buffer_size",
            "flush_denormal",
            "policy_class",
            "policy_kwargs",
        )
        first = self.agents[0]
        for agent in self.agents[1:]:
            differing = [key for key in keys if getattr(agent, key) != getattr(first, key)]
            if agent.train_freq != first.train_freq:
                differing.append("train_freq")
            if agent.device != first.device:
                differing.append("device")
            if agent.observation_space != first.observation_space:
                differing.append("observation_space")
            if agent.action_space != first.action_space:
                differing.append("action_space")
            if differing:
                raise ValueError(f"the agents differ in {differing}")

    # Training -------------------------------------------------------------------------------

    def learn(
        self,
        total_timesteps: int,
        callback: Callable[[MultiSeedDDPG], bool | None] | None = None,
        reset_num_timesteps: bool = True,
    ) -> MultiSeedDDPG:
        """Train every agent for ``total_timesteps`` env steps, as ``PaperDDPG.learn`` does
        each: rollouts of ``train_freq`` steps, then ``gradient_steps`` updates once past
        ``learning_starts``. ``callback(trainer)`` runs after each rollout and its updates
        (the agents are not synced there: call :meth:`sync` to read them); returning False
        stops training. The agents are synced at the end."""
        first = self.agents[0]
        for agent in self.agents:
            total, _ = agent._setup_learn(total_timesteps, None, reset_num_timesteps, "PaperDDPG")
        if first.flush_denormal:
            th.set_flush_denormal(True)
        train_freq = first.train_freq.frequency  # type: ignore[union-attr]
        try:
            while first.num_timesteps < total:
                for _ in range(train_freq):
                    self._env_step()
                if first.num_timesteps > 0 and first.num_timesteps > first.learning_starts:
                    steps = first.gradient_steps if first.gradient_steps >= 0 else train_freq
                    if steps > 0:
                        self.train(steps)
                if callback is not None and callback(self) is False:
                    break
        finally:
            self.sync()
            for agent in self.agents:
                agent.policy.set_training_mode(False)
        return self

    def _actions(self) -> np.ndarray | None:
        """All agents' policy actions in [-1, 1], (K, action dim), or None during warm-up."""
        first = self.agents[0]
        learning_starts = 0 if first.warmup == "policy" else first.learning_starts
        if first.num_timesteps < learning_starts:
            return None
        observations = np.stack([agent._last_obs[0] for agent in self.agents])  # type: ignore[index]
        # (K, features, 1): a minibatch of one per agent.
        x = th.as_tensor(observations, device=self.device).float().flatten(1).unsqueeze(-1)
        actions = self.update.act(x)
        return actions.reshape(self.k, -1).cpu().numpy()

    def _env_step(self) -> None:
        """One env step of every agent: SB3's ``collect_rollouts`` for one step and one env,
        with the policy actions of all agents from one stacked call."""
        policy_actions = self._actions()
        for k, agent in enumerate(self.agents):
            if policy_actions is None:
                unscaled = np.array([agent.action_space.sample()])
            else:
                shape = agent.action_space.shape
                unscaled = agent.policy.unscale_action(policy_actions[k].reshape((-1, *shape)))
            scaled = agent.policy.scale_action(unscaled)
            noise = agent.action_noise
            if noise is not None:
                scaled = np.clip(scaled + _draw_noise(noise, self.random_states[k]), -1, 1)
            env = agent.env
            assert env is not None
            new_obs, rewards, dones, infos = env.step(agent.policy.unscale_action(scaled))
            agent.num_timesteps += 1
            agent._update_info_buffer(infos, dones)
            agent._store_transition(agent.replay_buffer, scaled, new_obs, rewards, dones, infos)  # type: ignore[arg-type]
            agent._update_current_progress_remaining(agent.num_timesteps, agent._total_timesteps)
            agent._on_step()
            if dones[0]:
                agent._episode_num += 1
                if noise is not None:
                    noise.reset()

    def _batch(self, batch_size: int) -> tuple[th.Tensor, ...]:
        """Each agent's minibatch, drawn from its own stream as ``ReplayBuffer.sample`` draws,
        stacked feature-major: observations (K, features, B), rewards and dones (K, 1, B)."""
        k = self.k
        first = self.agents[0].replay_buffer
        assert first is not None
        shapes = {
            "observations": (k, int(np.prod(first.obs_shape)), batch_size),
            "next_observations": (k, int(np.prod(first.obs_shape)), batch_size),
            "actions": (k, first.action_dim, batch_size),
            "rewards": (k, 1, batch_size),
            "dones": (k, 1, batch_size),
        }
        arrays = self._buffers_of_batch
        if (
            arrays.get("observations") is None
            or arrays["observations"].shape != shapes["observations"]
        ):
            arrays.update({name: np.empty(shape, np.float32) for name, shape in shapes.items()})
        for i, agent in enumerate(self.agents):
            buffer = agent.replay_buffer
            assert buffer is not None
            rng = self.random_states[i]
            upper = buffer.buffer_size if buffer.full else buffer.pos
            index = rng.randint(0, upper, size=batch_size)
            env_index = rng.randint(0, high=buffer.n_envs, size=(batch_size,))
            arrays["observations"][i] = (
                buffer.observations[index, env_index].reshape(batch_size, -1).T
            )
            arrays["next_observations"][i] = (
                buffer.next_observations[index, env_index].reshape(batch_size, -1).T
            )
            arrays["actions"][i] = buffer.actions[index, env_index].T
            arrays["rewards"][i, 0] = buffer.rewards[index, env_index]
            arrays["dones"][i, 0] = buffer.dones[index, env_index] * (
                1 - buffer.timeouts[index, env_index]
            )
        return tuple(
            th.as_tensor(arrays[name], device=self.device)
            for name in ("observations", "actions", "next_observations", "rewards", "dones")
        )

    def train(self, gradient_steps: int) -> None:
        """``gradient_steps`` stacked updates, each on one minibatch per agent."""
        first = self.agents[0]
        for agent in self.agents:
            # Each optimizer's rate from its own schedule, as PaperDDPG.train() sets it.
            progress = agent._current_progress_remaining
            update_learning_rate(agent.actor.optimizer, agent.actor_lr_schedule(progress))
            update_learning_rate(agent.critic.optimizer, agent.critic_lr_schedule(progress))
            agent._n_updates += gradient_steps
        for groups, optimizer in (
            (self.actor_optim, first.actor.optimizer),
            (self.critic_optim, first.critic.optimizer),
        ):
            for group, param_group in zip(groups, optimizer.param_groups, strict=True):
                group.hyper["lr"] = param_group["lr"]
        self.update.settings = UpdateSettings.of(first)
        for _ in range(gradient_steps):
            observations, actions, next_observations, rewards, dones = self._batch(first.batch_size)
            self.last_losses = self.update.step(
                observations,
                actions,
                next_observations,
                rewards,
                dones,
                first.gamma,
                self.critic_optim,
                self.actor_optim,
            )

    # The agents --------------------------------------------------------------------------

    def sync(self) -> None:
        """Copy the stacked weights, statistics and Adam states into every agent's networks
        and optimizers, so that each is a complete ``PaperDDPG`` of its own."""
        with th.no_grad():
            for k, agent in enumerate(self.agents):
                for name in _NETWORKS:
                    mine = NetworkTensors.of(getattr(agent, name))
                    stacked: NetworkTensors = getattr(self.update, name)
                    for field in ("params", "means", "variances", "counters"):
                        targets = getattr(mine, field)
                        if targets:
                            th._foreach_copy_(targets, [t[k] for t in getattr(stacked, field)])
                for groups, optimizer in (
                    (self.actor_optim, agent.actor.optimizer),
                    (self.critic_optim, agent.critic.optimizer),
                ):
                    for group, param_group in zip(groups, optimizer.param_groups, strict=True):
                        for j, param in enumerate(param_group["params"]):
                            state = adam_state(optimizer, param, param_group)
                            state["exp_avg"].copy_(group.exp_avgs[j][k])
                            state["exp_avg_sq"].copy_(group.exp_avg_sqs[j][k])
                            state["step"].copy_(group.steps[j])

    def evaluate(
        self,
        episodes: int,
        eval_envs: Sequence[VecEnv],
        eval_seeds: Sequence[int] | None = None,
    ) -> list[tuple[list[float], list[int]]]:
        """Returns and lengths of ``episodes`` deterministic episodes of each agent on its own
        evaluation env, seeded with its eval seed (default ``seed + EVAL_SEED_OFFSET``) each
        time, as the benchmark harness evaluates. Draws nothing from the training streams."""
        if len(eval_envs) != self.k:
            raise ValueError(f"{len(eval_envs)} eval envs for {self.k} agents")
        if eval_seeds is None:
            eval_seeds = [seed + EVAL_SEED_OFFSET for seed in self.seeds]
        self.sync()
        results = []
        for agent, env, seed in zip(self.agents, eval_envs, eval_seeds, strict=True):
            env.seed(int(seed))
            returns, lengths = evaluate_policy(
                agent,
                env,
                n_eval_episodes=episodes,
                deterministic=True,
                return_episode_rewards=True,
                warn=False,
            )
            results.append(([float(r) for r in returns], [int(n) for n in lengths]))  # type: ignore[union-attr]
        return results

    def save(self, folder: str | Path, name: str = "seed_{seed}") -> list[Path]:
        """Save every agent as an ordinary ``PaperDDPG`` zip, ``folder/seed_<seed>.zip``."""
        self.sync()
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        paths = []
        for agent, seed in zip(self.agents, self.seeds, strict=True):
            path = folder / f"{name.format(seed=seed)}.zip"
            agent.save(path)
            paths.append(path)
        return paths


@dataclasses.dataclass
class SeedsResult:
    """What :func:`train_seeds` did: the evaluation rows (the harness's ``evaluations.csv``
    columns), the saved models per seed (None when not saved), and the trainer."""

    evaluations: list[dict[str, Any]]
    models: dict[int, Path]
    trainer: MultiSeedDDPG


def train_seeds(
    env_id: EnvSource,
    seeds: Sequence[int],
    total_steps: int,
    eval_every: int,
    eval_episodes: int,
    callback_per_eval: Callable[[list[dict[str, Any]]], bool | None] | None = None,
    save_dir: str | Path | None = None,
    eval_seeds: Sequence[int] | None = None,
    algo: str = "ddpg_paper",
    **paper_ddpg_kwargs: Any,
) -> SeedsResult:
    """Train one ``PaperDDPG`` per seed in lockstep (:class:`MultiSeedDDPG`) for
    ``total_steps`` env steps, evaluating every agent at step 0, then at the first rollout
    boundary at or past every ``eval_every`` steps, and at the end, as the benchmark harness
    does: ``eval_episodes`` deterministic episodes on a separate env per seed, seeded with its
    eval seed (default ``seed + EVAL_SEED_OFFSET``, the harness's) every time.

    :param env_id: env id (or a factory of fresh envs, for training and evaluation alike)
    :param seeds: one agent per seed
    :param total_steps: env steps per agent
    :param eval_every: steps between evaluations
    :param eval_episodes: episodes per evaluation
    :param callback_per_eval: called after each evaluation with its rows (one per seed, the
        harness's ``evaluations.csv`` columns: algo, env, seed, step, return, return_std,
        episodes, episode_length, wall_time_s); returning False stops training
    :param save_dir: where to save each agent as ``seed_<seed>.zip`` at the end (None: no save)
    :param eval_seeds: evaluation seeds per agent
    :param algo: the rows' algorithm name
    :param paper_ddpg_kwargs: keyword arguments of every ``PaperDDPG`` (policy_kwargs,
        action_noise, learning_starts, device, ...); ``policy`` defaults to ``PaperMlpPolicy``
    :return: the rows, the saved paths and the trainer (its agents hold the trained models)
    """
    if total_steps < 0 or eval_every <= 0 or eval_episodes <= 0:
        raise ValueError(
            "total_steps must be >= 0, eval_every and eval_episodes > 0, got "
            f"{total_steps}, {eval_every}, {eval_episodes}"
        )
    policy = paper_ddpg_kwargs.pop("policy", "PaperMlpPolicy")
    trainer = MultiSeedDDPG.make(env_id, seeds, policy=policy, **paper_ddpg_kwargs)
    eval_envs = [make_eval_env(env_id) for _ in trainer.agents]
    env_name = env_id if isinstance(env_id, str) else getattr(env_id, "__name__", str(env_id))
    rows: list[dict[str, Any]] = []
    start = time.perf_counter()
    next_eval = 0
    stopped = False

    def evaluate() -> bool:
        nonlocal next_eval
        step = trainer.num_timesteps
        results = trainer.evaluate(eval_episodes, eval_envs, eval_seeds)
        new = [
            {
                "algo": algo,
                "env": env_name,
                "seed": seed,
                "step": step,
                "return": float(np.mean(returns)),
                "return_std": float(np.std(returns)),
                "episodes": len(returns),
                "episode_length": float(np.mean(lengths)),
                "wall_time_s": round(time.perf_counter() - start, 2),
            }
            for seed, (returns, lengths) in zip(trainer.seeds, results, strict=True)
        ]
        rows.extend(new)
        while next_eval <= step:
            next_eval += eval_every
        return not (callback_per_eval is not None and callback_per_eval(new) is False)

    def on_rollout(_: MultiSeedDDPG) -> bool:
        nonlocal stopped
        if trainer.num_timesteps >= next_eval and trainer.num_timesteps < total_steps:
            stopped = not evaluate()
        return not stopped

    try:
        if evaluate() and total_steps > 0:
            trainer.learn(total_steps, callback=on_rollout)
            if not stopped:
                evaluate()  # the last evaluation is at the final step
        models = trainer.save(save_dir) if save_dir is not None else []
    finally:
        for env in eval_envs:
            env.close()
        for agent in trainer.agents:
            if agent.env is not None:
                agent.env.close()
    return SeedsResult(rows, dict(zip(trainer.seeds, models, strict=False)), trainer)

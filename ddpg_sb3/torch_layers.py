"""Layers of the paper's networks: batch norm whose statistics can be frozen, the input
extractors (batch norm on the state input; the pixel conv stack), and the paper's initialization.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from contextlib import contextmanager

import torch as th
from gymnasium import spaces
from stable_baselines3.common.preprocessing import get_flattened_obs_dim, is_image_space
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn
from torch.nn import functional as F

from ddpg_sb3 import paper


class _FreezableBatchNorm:
    """Mixin: with ``update_stats = False`` a batch-norm layer normalizes with the batch
    statistics, in train or eval mode, but leaves the running statistics and
    ``num_batches_tracked`` untouched (the actor loss re-normalizing the critic's minibatch; a
    target network normalizing with its own statistics of the next states)."""

    update_stats: bool = True

    def forward(self, x: th.Tensor) -> th.Tensor:
        if not self.update_stats:
            self._check_input_dim(x)  # type: ignore[attr-defined]
            return F.batch_norm(x, None, None, self.weight, self.bias, True, 0.0, self.eps)  # type: ignore[attr-defined]
        return super().forward(x)  # type: ignore[misc]


class BatchNorm1d(_FreezableBatchNorm, nn.BatchNorm1d):
    """``nn.BatchNorm1d`` whose running-statistics update can be switched off."""


class BatchNorm2d(_FreezableBatchNorm, nn.BatchNorm2d):
    """``nn.BatchNorm2d`` whose running-statistics update can be switched off."""


def batch_norm_layers(module: nn.Module) -> list[nn.modules.batchnorm._BatchNorm]:
    """All batch-norm layers of ``module``."""
    return [m for m in module.modules() if isinstance(m, nn.modules.batchnorm._BatchNorm)]


@contextmanager
def frozen_batch_norm_stats(layers: Iterable[_FreezableBatchNorm]) -> Iterator[None]:
    """Run ``layers`` with batch statistics, without updating their running statistics, in
    either mode (restored on exit)."""
    layers = list(layers)
    for layer in layers:
        layer.update_stats = False
    try:
        yield
    finally:
        for layer in layers:
            layer.update_stats = True


def fan_in_uniform_(layer: nn.Linear | nn.Conv2d) -> None:
    """The paper's hidden-layer init: weights and biases U[-1/sqrt(f), 1/sqrt(f)], f = fan-in."""
    bound = 1.0 / math.sqrt(layer.weight[0].numel())
    nn.init.uniform_(layer.weight, -bound, bound)
    if layer.bias is not None:
        nn.init.uniform_(layer.bias, -bound, bound)


def final_uniform_(layer: nn.Linear, bound: float) -> None:
    """The paper's final-layer init: weights and biases U[-bound, bound] (3e-3; pixels 3e-4)."""
    nn.init.uniform_(layer.weight, -bound, bound)
    if layer.bias is not None:
        nn.init.uniform_(layer.bias, -bound, bound)


class PaperMlpExtractor(BaseFeaturesExtractor):
    """Flattens the low-dimensional state and batch-normalizes it ("batch normalization on the
    state input").

    A ``Dict`` of boxes (a goal-conditioned observation: ``observation``, ``achieved_goal``,
    ``desired_goal``) is one state vector, its parts concatenated in the space's key order as
    SB3's ``CombinedExtractor`` does: the paper's networks take one vector, and HER needs the
    ``Dict`` kept as it is up to the network.

    :param observation_space: a ``Box``, or a ``Dict`` of ``Box`` spaces
    :param batch_norm: whether to normalize the input (the paper's Figure 2 ablation turns it off)
    """

    def __init__(self, observation_space: spaces.Space, batch_norm: bool = True) -> None:
        parts = (
            dict(observation_space.spaces)
            if isinstance(observation_space, spaces.Dict)
            else {"": observation_space}
        )
        if not all(isinstance(part, spaces.Box) for part in parts.values()):
            raise TypeError(
                "PaperMlpExtractor needs a Box observation space or a Dict of Box spaces, got "
                f"{observation_space}"
            )
        features_dim = sum(get_flattened_obs_dim(part) for part in parts.values())
        super().__init__(observation_space, features_dim)
        self.keys = list(parts) if isinstance(observation_space, spaces.Dict) else None
        self.flatten = nn.Flatten()
        # Standardization only: a scale and shift here would be absorbed by the first layer
        # (the shift exactly, with a zero gradient, since that layer is batch-normalized too).
        self.norm: nn.Module = (
            BatchNorm1d(features_dim, affine=False) if batch_norm else nn.Identity()
        )

    def forward(self, observations: th.Tensor | dict[str, th.Tensor]) -> th.Tensor:
        if self.keys is None:
            return self.norm(self.flatten(observations))
        return self.norm(th.cat([self.flatten(observations[key]) for key in self.keys], dim=1))


def _conv_out(size: int, kernel: int, stride: int) -> int:
    return (size - kernel) // stride + 1


class PaperCnnExtractor(BaseFeaturesExtractor):
    """The paper's pixel stack: batch norm on the image input, then 3 conv layers of 32 filters
    (conv -> batch norm -> ReLU), no pooling, flattened.

    The paper gives no kernel sizes or strides; the defaults (3x3, stride 2) are ours, see
    ``ddpg_sb3.paper``. Images arrive channels-first and scaled to [0, 1] by SB3's preprocessing.

    :param observation_space: a channels-first uint8 image space, e.g. (9, 64, 64)
    :param batch_norm: batch norm on the input and after every conv layer
    :param n_filters: filters per conv layer
    :param kernel_sizes: one kernel size per conv layer
    :param strides: one stride per conv layer
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        batch_norm: bool = True,
        n_filters: int = paper.PIXEL_CONV_FILTERS,
        kernel_sizes: tuple[int, ...] = paper.PIXEL_CONV_KERNEL_SIZES,
        strides: tuple[int, ...] = paper.PIXEL_CONV_STRIDES,
    ) -> None:
        if not (isinstance(observation_space, spaces.Box) and len(observation_space.shape) == 3):
            raise TypeError(
                "PaperCnnExtractor needs a (channels, height, width) Box space, "
                f"got {observation_space}"
            )
        if not is_image_space(observation_space, check_channels=False, normalized_image=True):
            raise TypeError(
                f"PaperCnnExtractor needs an image observation space, got {observation_space}"
            )
        if len(kernel_sizes) != len(strides):
            raise ValueError(f"kernel_sizes {kernel_sizes} and strides {strides} differ in length")
        channels, height, width = observation_space.shape
        # Input standardization without scale and shift, and no conv bias before batch norm:
        # the next batch norm cancels both (see PaperMlpExtractor).
        layers: list[nn.Module] = [BatchNorm2d(channels, affine=False)] if batch_norm else []
        in_channels = channels
        for kernel, stride in zip(kernel_sizes, strides, strict=True):
            conv = nn.Conv2d(
                in_channels, n_filters, kernel_size=kernel, stride=stride, bias=not batch_norm
            )
            fan_in_uniform_(conv)
            layers.append(conv)
            if batch_norm:
                layers.append(BatchNorm2d(n_filters))
            layers.append(nn.ReLU())
            in_channels = n_filters
            height, width = _conv_out(height, kernel, stride), _conv_out(width, kernel, stride)
            if height < 1 or width < 1:
                raise ValueError(
                    f"image {observation_space.shape[1:]} is too small for kernels {kernel_sizes} "
                    f"with strides {strides}"
                )
        layers.append(nn.Flatten())
        super().__init__(observation_space, n_filters * height * width)
        self.cnn = nn.Sequential(*layers)

    def forward(self, observations: th.Tensor) -> th.Tensor:
        return self.cnn(observations)

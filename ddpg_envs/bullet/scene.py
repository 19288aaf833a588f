"""The Jenga scene: three upright blocks in a row on a table.

:class:`JengaScene` owns the bodies of the scene, their seeded start poses and the per-step reads,
as panda-gym's task owns its objects; what the agent is asked to do with them (observation,
reward, success, episode end) is :mod:`ddpg_envs.bullet.task`'s.
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as p

from ddpg_envs.bullet.sim import BulletSim

BLOCK_URDF = "jenga/jenga.urdf"
TABLE_URDF = "table/table.urdf"
PLANE_URDF = "plane.urdf"
BLOCK_SIZE = (0.15, 0.05, 0.03)  # m, the collision box of jenga.urdf (its local x, y, z)
BLOCK_MASS = 0.05  # kg, jenga.urdf
TABLE_TOP = 0.625  # m: table.urdf's top box is centred at z = 0.6 and 0.05 thick
# Standing upright: the block's long (local x) axis vertical, its 0.05 m face towards the arm.
UPRIGHT = p.getQuaternionFromEuler((0.0, math.pi / 2, 0.0))
BLOCK_REST_Z = TABLE_TOP + BLOCK_SIZE[0] / 2
# Seen from the arm (looking along +x), "left" is +y.
TARGETS = ("left", "middle", "right")
TARGET_SIDE = {"left": 1.0, "middle": 0.0, "right": -1.0}
TARGET_RGBA = (0.9, 0.15, 0.1, 1.0)  # the marked target block: red, unlike the wooden others
# A block whose centre is this far below the table top has left the table.
OFF_TABLE_DROP = 0.05  # m
OFF_TABLE_Z = TABLE_TOP - OFF_TABLE_DROP
# Defaults of the layout (the paper left them open; reasons in the JengaEnv docstring).
BLOCK_NOISE = 0.01  # m, uniform, on each block's start x and y
BLOCK_SPACING = 0.1  # m between block centres
ROW_CENTER = (-0.1, 0.0)  # the middle block, 0.55 m in front of the arm's base

Positions = list[tuple[float, float, float]]  # the blocks' centres, as JengaScene.read gives them


class JengaScene:
    """The plane, the table and the three blocks, their start poses and their state.

    Args:
        sim: the world to build into (the plane, the table and the three blocks, loaded once).
        row_center: world (x, y) of the middle block's start position, m.
        block_spacing: y distance between neighbouring block centres, m.
        block_noise: half-width of the uniform noise added per episode to each block's start x
            and y, m.
        visuals: ``"full"``, ``"coarse"`` or ``"none"`` visual meshes, see
            :func:`~ddpg_envs.bullet.sim.urdf_variant`.
    """

    def __init__(
        self,
        sim: BulletSim,
        row_center: tuple[float, float] = ROW_CENTER,
        block_spacing: float = BLOCK_SPACING,
        block_noise: float = BLOCK_NOISE,
        visuals: str = "full",
    ) -> None:
        if not block_spacing > BLOCK_SIZE[1]:
            raise ValueError(
                f"JengaScene: block_spacing must exceed the block width {BLOCK_SIZE[1]} m so the "
                f"blocks do not overlap, got {block_spacing}"
            )
        if block_noise < 0 or 2 * block_noise >= block_spacing - BLOCK_SIZE[1]:
            raise ValueError(
                f"JengaScene: block_noise must be >= 0 and small enough that blocks cannot overlap "
                f"(< {(block_spacing - BLOCK_SIZE[1]) / 2:.3f} m), got {block_noise}"
            )
        self.sim = sim
        self.block_noise = float(block_noise)
        c = sim.client
        sim.load_urdf(PLANE_URDF, visuals=visuals)
        sim.load_urdf(TABLE_URDF, visuals=visuals, useFixedBase=True)
        self.nominal = np.array(
            [
                [row_center[0], row_center[1] + TARGET_SIDE[name] * block_spacing, BLOCK_REST_Z]
                for name in TARGETS
            ]
        )
        # No URDF_USE_INERTIA_FROM_FILE flag: Bullet then computes the inertia from the collision
        # box and the mass (jenga.urdf's own inertia, 1 kg m^2, is a placeholder ~1e4 too big).
        self.blocks = tuple(
            sim.load_urdf(
                BLOCK_URDF, visuals=visuals, basePosition=pos.tolist(), baseOrientation=UPRIGHT
            )
            for pos in self.nominal
        )
        self._start = self.nominal.tolist()
        self._client = c
        # Each block's own colour, to restore when another block becomes the marked target.
        self._colors = [
            [(shape[1], shape[7]) for shape in p.getVisualShapeData(body, physicsClientId=c)]
            for body in self.blocks
        ]
        self._marked: int | None = None

    def mark(self, index: int | None) -> None:
        """Colours block ``index`` with :data:`TARGET_RGBA` (``None``: no block), so that a
        camera sees which block is the target; the other blocks get their own colours back."""
        if index == self._marked:
            return
        for i, (body, colors) in enumerate(zip(self.blocks, self._colors, strict=True)):
            for link, color in colors:
                rgba = TARGET_RGBA if i == index else color
                p.changeVisualShape(body, link, rgbaColor=rgba, physicsClientId=self._client)
        self._marked = index

    def reset(self, rng: np.random.Generator) -> None:
        """Puts the blocks upright at rest at their nominal positions plus seeded noise."""
        start = self.nominal.copy()
        if self.block_noise > 0:
            start[:, :2] += rng.uniform(-self.block_noise, self.block_noise, size=(3, 2))
        self._start = start.tolist()
        for body, pos in zip(self.blocks, start, strict=True):
            p.resetBasePositionAndOrientation(
                body, pos.tolist(), UPRIGHT, physicsClientId=self._client
            )
            p.resetBaseVelocity(
                body, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), physicsClientId=self._client
            )

    def read(self) -> tuple[Positions, list[float]]:
        """The blocks' positions, and their flat observation (position, linear and angular
        velocity per block, 27 floats).

        Plain Python sequences, not numpy: this runs every step, and numpy's per-call overhead on
        3-vectors would cost more than the Bullet queries themselves.
        """
        c = self._client
        positions = []
        flat: list[float] = []
        for body in self.blocks:
            pos, _ = p.getBasePositionAndOrientation(body, physicsClientId=c)
            lin, ang = p.getBaseVelocity(body, physicsClientId=c)
            positions.append(pos)
            flat += pos
            flat += lin
            flat += ang
        return positions, flat

    def displacements(self, positions: Positions) -> list[float]:
        """Per block, the distance of its centre from its start position, m."""
        return [math.dist(pos, start) for pos, start in zip(positions, self._start, strict=True)]

    @property
    def start(self) -> np.ndarray:
        """(3, 3) start positions of this episode's blocks."""
        return np.array(self._start)

    def snapshot(self) -> tuple[list, list]:
        """Every block's position, orientation, linear and angular velocity, and the start
        positions, for :meth:`restore` in a rebuilt world."""
        c = self._client
        bodies = []
        for body in self.blocks:
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=c)
            lin, ang = p.getBaseVelocity(body, physicsClientId=c)
            bodies.append((pos, orn, lin, ang))
        return bodies, self._start

    def restore(self, snapshot: tuple[list, list]) -> None:
        c = self._client
        bodies, self._start = snapshot
        for body, (pos, orn, lin, ang) in zip(self.blocks, bodies, strict=True):
            p.resetBasePositionAndOrientation(body, pos, orn, physicsClientId=c)
            p.resetBaseVelocity(body, lin, ang, physicsClientId=c)

    @staticmethod
    def off_table(positions: Positions) -> list[int]:
        """Indices of the blocks that have left the table (fallen below its top)."""
        return [i for i, pos in enumerate(positions) if pos[2] < OFF_TABLE_Z]

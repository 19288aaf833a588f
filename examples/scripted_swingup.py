"""Demo: a hand-written swing-up controller on ``ddpg_envs/CartpoleSwingup-v0``.

Runs one episode, prints its return beside a random policy's, and writes a video and a strip of
frames. Usage::

    python examples/scripted_swingup.py [--env ddpg_envs/CartpoleSwingup-v0] [--out demo_output]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import cv2
import gymnasium as gym
import numpy as np

import ddpg_envs
from ddpg_envs.scripted.cartpole import CartpoleSwingUpController

VIDEO_FPS = 25  # the env runs at 100 steps/s; every 4th frame keeps real time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="ddpg_envs/CartpoleSwingup-v0")
    parser.add_argument("--out", type=Path, default=Path("demo_output"))
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    gym.register_envs(ddpg_envs)

    env = gym.make(args.env, render_mode="rgb_array", width=480, height=360)
    controller = CartpoleSwingUpController(env.unwrapped)
    frame_every = round(env.metadata["render_fps"] / VIDEO_FPS)

    obs, _ = env.reset(seed=args.seed)
    frames, total, done, step = [env.render()], 0.0, False, 0
    while not done:
        obs, reward, terminated, truncated, _ = env.step(controller(obs))
        total += reward
        done = terminated or truncated
        step += 1
        if step % frame_every == 0:
            frames.append(env.render())
    env.close()

    random_env = gym.make(args.env)
    random_env.reset(seed=args.seed)
    random_env.action_space.seed(args.seed)
    random_total, done = 0.0, False
    while not done:
        _, reward, terminated, truncated, _ = random_env.step(random_env.action_space.sample())
        random_total += reward
        done = terminated or truncated

    args.out.mkdir(parents=True, exist_ok=True)
    video = args.out / "cartpole_swingup.mp4"
    height, width, _ = frames[0].shape
    writer = cv2.VideoWriter(
        str(video), cv2.VideoWriter_fourcc(*"mp4v"), VIDEO_FPS, (width, height)
    )
    for frame in frames:
        writer.write(cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
    writer.release()
    strip = args.out / "cartpole_swingup_frames.png"
    picks = np.linspace(0, len(frames) - 1, 6).astype(int)
    cv2.imwrite(str(strip), cv2.cvtColor(np.hstack([frames[i] for i in picks]), cv2.COLOR_RGB2BGR))

    print(
        f"{args.env}: scripted swing-up return {total:.1f} over {step} steps "
        f"(random policy: {random_total:.1f}; the maximum is {step})"
    )
    print(f"video:  {video.resolve()}")
    print(f"frames: {strip.resolve()}")


if __name__ == "__main__":
    main()

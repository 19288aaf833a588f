"""Generates the site's pages from the package and the committed results, at build time.

Run by mkdocs-gen-files (``mkdocs.yml``), so that the pages always say what the code and the
reports say:

- ``envs/<task>.md``: one page per env class of ``ddpg_envs.registry.ENV_TABLE``: the ids that
  use it with their registry kwargs, time limit and spaces (from ``gym.make``), the animation
  that ``scripts/render_env_media.py`` committed (and which actor drove it), and the class
  docstring (its observation, action, reward, start state, episode end, arguments and version
  tables), RST tables converted to Markdown;
- the id tables appended to ``envs/index.md`` and ``envs/pixels.md``;
- ``envs/versions.md``: the registry module's docstring, which states the versioning policy;
- ``results/<name>/``: every ``benchmarks/results/<name>/report/`` folder as the harness wrote
  it (``report.md`` becomes the page; its curves and CSVs keep their relative links).

Nothing here renders images: ``make docs-media`` does, and its files are committed.
"""

from __future__ import annotations

import importlib
import inspect
import json
import re
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import gymnasium as gym
import mkdocs_gen_files
import numpy as np
from gymnasium import spaces

import ddpg_envs
from ddpg_envs import registry

sys.path.insert(0, str(Path(__file__).resolve().parent))
from docstrings import to_markdown  # docs/ is not a package: found through sys.path

ROOT = Path(__file__).resolve().parents[1]
MEDIA = ROOT / "docs" / "assets" / "envs"
RESULTS = ROOT / "benchmarks" / "results"
# Nav titles and one-line descriptions of the committed results folders; a folder not listed
# here still gets its page, under its own name.
RESULT_TITLES: dict[str, tuple[str, str]] = {
    "paper": (
        "Paper sweep",
        "every Table 1 task with `ddpg_paper`, TD3 and SAC, 2 seeds, 50k-100k steps, and "
        "the pixel `FixedReacherPixels-v0`",
    ),
    "recipe": ("Recipe", "`PaperDDPG`'s recipes on `Pendulum-v1` and `CartpoleBalance-v0`"),
    "recipe_swingup": ("Recipe: swing-up", "the recipes and TD3 on `CartpoleSwingup-v0`"),
    "recipe_ablations": (
        "Figure 2 ablations",
        "the paper's Figure 2 ablations (batch norm, target networks) on `Pendulum-v1`",
    ),
    "pre_tanh_l2": ("Pre-tanh penalty", "`actor_pre_tanh_l2=0.01` on `FixedReacher-v0`"),
    "pre_tanh_l2_tasks": (
        "Pre-tanh penalty: other tasks",
        "`actor_pre_tanh_l2=0.01` on five other tasks",
    ),
    "reliability": (
        "Reliability screen",
        "the pre-tanh penalty against the paper's actor loss, 4 seeds, six tasks (the default's "
        "evidence)",
    ),
    "arm_reacher": (
        "20-arm Reacher",
        "`ArmReacher-v0`: its sources' DDPG recipe, with and without the pre-tanh penalty, and "
        "PPO; training episodes and episodes until solved",
    ),
    "arm_reacher_goal_0.1": (
        "20-arm Reacher, 0.1 m goal",
        "`ArmReacher-v0` with a goal radius of 0.1 m instead of 0.2 m",
    ),
    "table1": (
        "Table 1 at the paper's scale",
        "`ddpg_paper` and TD3 on the 9 low-dimensional rows, 5 seeds x 100k steps",
    ),
    "value_estimates": (
        "Value estimates",
        "the critic's Q against the realized return per evaluation, on swing-up and "
        "FixedReacher seeds that collapse and seeds that do not",
    ),
    "target_bounds": (
        "Target bounds",
        "the same seeds with the TD target clipped to the reachable returns",
    ),
    "layer_norm": (
        "Layer norm",
        "`ddpg_paper` with layer norm in actor and critic on the Table 1 rows whose seeds "
        "collapsed, 4 seeds x 100k",
    ),
    "layer_norm_tasks": (
        "Layer norm: other tasks",
        "`ddpg_paper` with layer norm on the controls and the gripper tasks, 4 seeds x 50k",
    ),
    "her": ("HER", "`GripperGoal-v0` with HER: `ddpg_paper`, TD3, SAC"),
    "her_250": ("HER, 250-step episodes", "`GripperGoal-v0` with HER on 250-step episodes"),
    "smoke": ("Smoke sweep", "the harness's own check: 3,000 steps, which measure no learning"),
}


def _number(x: Any) -> str:
    return f"{float(x):g}"


def format_space(space: gym.Space) -> str:
    """A space in one line, with uniform bounds written once (``Box(-1, 1, (3,), float32)``)."""
    if isinstance(space, spaces.Dict):
        inner = ", ".join(f"{key}={format_space(sub)}" for key, sub in space.spaces.items())
        return f"Dict({inner})"
    if isinstance(space, spaces.Box):
        low, high = space.low.flat[0], space.high.flat[0]
        if np.all(space.low == low) and np.all(space.high == high):
            return f"Box({_number(low)}, {_number(high)}, {space.shape}, {space.dtype})"
    return str(space)


def format_kwargs(kwargs: dict[str, Any]) -> str:
    if not kwargs:
        return "(none)"
    return ", ".join(f"`{key}={value!r}`" for key, value in kwargs.items())


def env_class(entry_point: str) -> type:
    module, name = entry_point.split(":")
    return getattr(importlib.import_module(module), name)


def page_slug(cls: type) -> str:
    words = re.findall(r"[A-Z][a-z0-9]*", cls.__name__.removesuffix("Env"))
    return "-".join(w.lower() for w in words)


def page_title(cls: type) -> str:
    return " ".join(re.findall(r"[A-Z][a-z0-9]*", cls.__name__.removesuffix("Env")))


def split_docstring(cls: type) -> tuple[str, str]:
    """The class docstring as Markdown: (text before its first ``##`` heading, the rest)."""
    text = to_markdown(inspect.getdoc(cls) or "")
    match = re.search(r"^## ", text, flags=re.MULTILINE)
    if not match:
        return text, ""
    return text[: match.start()].rstrip(), text[match.start() :]


def media() -> dict[str, Any]:
    path = MEDIA / "media.json"
    return json.loads(path.read_text()) if path.exists() else {}


def clip_of(entry: registry.EnvEntry, clips: dict[str, Any]) -> dict[str, Any] | None:
    clip = clips.get(entry.id)
    return clip if clip and (MEDIA / clip.get("file", "")).is_file() else None


def id_card(entry: registry.EnvEntry, clip: dict[str, Any] | None) -> list[str]:
    """One id as a card of the page's grid: its animation and spaces."""
    env = gym.make(entry.id)
    lines = [f"-   **`{entry.name}`**", ""]
    if clip:
        fps = 1000 / clip["frame_ms"]
        lines += [
            f'    ![{entry.name}](../assets/envs/{clip["file"]}){{ width="{clip["size"]}" }}',
            "",
            f"    <small>{clip['seconds']:g} simulated s at {fps:.3g} frames/s</small>",
            "",
        ]
    else:
        lines += ["    No animation committed yet (`make docs-media` renders it).", ""]
    lines += [
        f"    observation `{format_space(env.observation_space)}`<br>",
        f"    action `{format_space(env.action_space)}`<br>",
        f"    control step `dt` = {env.unwrapped.dt:.4g} s",
        "",
    ]
    env.close()
    return lines


def animation_notes(entries: list[registry.EnvEntry], clips: dict[str, Any]) -> list[str]:
    """Which actor drove each animation, once per actor."""
    by_actor: dict[str, list[str]] = {}
    shared = []
    for e in entries:
        clip = clip_of(e, clips)
        if not clip:
            continue
        by_actor.setdefault(clip["actor"], []).append(f"`{e.name}`")
        if clip.get("same_as"):
            shared.append(f"`{e.name}` shows the animation of `{clip['same_as']}`")
    if not by_actor:
        return []
    lines = [
        "**Animations** (rendered headless by `make docs-media` from seeded episodes, a new "
        "episode from the next seed where one ends):",
        "",
    ]
    lines += [f"- {', '.join(ids)}: driven by {actor}." for actor, ids in by_actor.items()]
    if shared:
        lines.append(
            f"- {'; '.join(shared)}: the same physics, start states and actor (they differ in "
            "what they reward or observe)."
        )
    return [*lines, ""]


def env_page(entries: list[registry.EnvEntry], clips: dict[str, Any]) -> str:
    cls = env_class(entries[0].entry_point)
    intro, sections = split_docstring(cls)
    lines = [f"# {page_title(cls)}", "", intro, ""]
    lines += [
        f"Class: `{cls.__module__}.{cls.__qualname__}`. The sections below the animations are "
        "its docstring (`help()` shows the same).",
        "",
        "## Registered ids",
        "",
        "| id | registry kwargs | `max_episode_steps` | paper's Table 1 task | pixel id |",
        "|---|---|---|---|---|",
    ]
    pixel_names = {e.kwargs["env_id"]: e.name for e in registry.pixel_entries()}
    for e in entries:
        pixel = f"`{pixel_names[e.id]}`" if e.id in pixel_names else "-"
        lines.append(
            f"| `{e.id}` | {format_kwargs(dict(e.kwargs))} | {e.max_episode_steps} | "
            f"{e.paper_task or '-'} | {pixel} |"
        )
    lines += ["", '<div class="grid cards" markdown>', ""]
    for e in entries:
        lines += id_card(e, clip_of(e, clips))
    lines += ["</div>", ""]
    lines += animation_notes(entries, clips)
    lines += [sections, ""]
    return "\n".join(lines)


def env_pages(clips: dict[str, Any]) -> list[tuple[str, str, list[registry.EnvEntry]]]:
    """(title, file, entries) of each env class, in table order, its page written."""
    order: list[str] = []
    for e in registry.ENV_TABLE:
        if e.entry_point not in order:
            order.append(e.entry_point)
    pages = []
    for entry_point in order:
        entries = [e for e in registry.ENV_TABLE if e.entry_point == entry_point]
        cls = env_class(entry_point)
        path = f"envs/{page_slug(cls)}.md"
        with mkdocs_gen_files.open(path, "w") as f:
            f.write(env_page(entries, clips))
        pages.append((page_title(cls), path.removeprefix("envs/"), entries))
    return pages


def overview_table(pages: list[tuple[str, str, list[registry.EnvEntry]]]) -> str:
    lines = [
        "",
        "## Every registered id",
        "",
        "Generated from `ddpg_envs.registry.ENV_TABLE` and `gym.make(id)` when this site was "
        "built. Every id also has a pixel version, listed on [Pixels](pixels.md).",
        "",
        "| id | task page | observation | action | `max_episode_steps` | paper's Table 1 task |",
        "|---|---|---|---|---|---|",
    ]
    for title, file, entries in pages:
        for e in entries:
            env = gym.make(e.id)
            obs = env.observation_space
            shape = "Dict" if isinstance(obs, spaces.Dict) else str(obs.shape)
            lines.append(
                f"| `{e.name}` | [{title}]({file}) | {shape} | {env.action_space.shape} | "
                f"{e.max_episode_steps} | {e.paper_task or '-'} |"
            )
            env.close()
    return "\n".join([*lines, ""])


def pixel_table() -> str:
    lines = [
        "",
        "## Every pixel id",
        "",
        "Generated from `ddpg_envs.registry.pixel_entries()` and `gym.make(id)` when this site "
        "was built.",
        "",
        "| pixel id | task | observation space | action space | `max_episode_steps` | "
        "task kwargs it adds |",
        "|---|---|---|---|---|---|",
    ]
    for e in registry.pixel_entries():
        env = gym.make(e.id)
        task = e.kwargs["env_id"]
        extra = {k: v for k, v in e.kwargs.items() if k != "env_id"}
        lines.append(
            f"| `{e.name}` | `{task.removeprefix(registry.NAMESPACE + '/')}` | "
            f"`{format_space(env.observation_space)}` | `{format_space(env.action_space)}` | "
            f"{e.max_episode_steps} | {format_kwargs(extra) if extra else '-'} |"
        )
        env.close()
    return "\n".join([*lines, ""])


def versions_page() -> str:
    text = to_markdown(inspect.getdoc(registry) or "")
    # From the docstring's heading on versions, when it has one; else all of it.
    match = re.search(r"^#+ .*version", text, flags=re.MULTILINE | re.IGNORECASE)
    if match:
        text = "## " + text[match.start() :].lstrip("#").lstrip()
    lines = [
        "# Environment versions",
        "",
        "The versioning policy, as the docstring of `ddpg_envs.registry` states it:",
        "",
        text,
        "",
        "## Current versions",
        "",
        "| task | version | pixel version |",
        "|---|---|---|",
    ]
    pixel_names = {e.kwargs["env_id"]: e.name for e in registry.pixel_entries()}
    for e in registry.ENV_TABLE:
        base, _, version = e.name.rpartition("-v")
        lines.append(f"| `{base}` | v{version} | `{pixel_names.get(e.id, '-')}` |")
    return "\n".join([*lines, ""])


def planner_tables() -> str:
    from ddpg_envs.planning import PLANNER_TABLE, reference_scores
    from ddpg_envs.planning.score import markdown_table

    lines = [
        "",
        "## The planner of each id",
        "",
        "`ddpg_envs.planning.PLANNER_TABLE`, when this site was built:",
        "",
        "| id | planner | horizon | knobs | why |",
        "|---|---|---|---|---|",
    ]
    for env_id, spec in PLANNER_TABLE.items():
        knobs = format_kwargs(dict(spec.kwargs)) if spec.kwargs else "-"
        lines.append(f"| `{env_id}` | {spec.planner} | {spec.horizon:g} s | {knobs} | {spec.why} |")
    lines += [
        "",
        "## Stored scores",
        "",
        "`ddpg_envs/planning/reference_scores.json` as `python -m ddpg_envs.planning show "
        "--markdown` prints it: seeds 0 to episodes - 1 per id (`env.reset(seed=s)`), full "
        "episodes, the uniform random policy on the same seeds beside it.",
        "",
        markdown_table(reference_scores()),
        "",
    ]
    return "\n".join(lines)


def result_folders() -> list[Path]:
    folders = sorted(p.parents[1] for p in RESULTS.glob("*/report/report.md"))
    known = [n for n in RESULT_TITLES if (RESULTS / n / "report" / "report.md").is_file()]
    return [RESULTS / n for n in known] + [p for p in folders if p.name not in RESULT_TITLES]


def copy_tree(source: Path, target: str) -> None:
    for path in sorted(p for p in source.rglob("*") if p.is_file()):
        relative = path.relative_to(source).as_posix()
        name = "index.md" if relative == "report.md" else relative
        with mkdocs_gen_files.open(f"{target}/{name}", "wb") as f:
            f.write(path.read_bytes())


def results_pages() -> list[tuple[str, str]]:
    nav = []
    index = [
        "# Results",
        "",
        "Each page below is the report that `python -m ddpg_sb3.bench report` wrote for a "
        "committed runs folder, `benchmarks/results/<name>/`, included as it is when this site "
        "is built (its curves, `evaluations.csv` and `scores.csv` beside it). The specs that "
        "produced each folder are in `benchmarks/specs/` and in the folder's own `specs/`; "
        "every run's `run.json` records its configuration, versions, commit and machine "
        "(see [Reproducibility](../reproducibility.md)).",
        "",
        "| results | what it holds | runs |",
        "|---|---|---|",
    ]
    for folder in result_folders():
        title, about = RESULT_TITLES.get(folder.name, (folder.name, ""))
        copy_tree(folder / "report", f"results/{folder.name}")
        report = (folder / "report" / "report.md").read_text()
        runs = re.search(r"from (\d+) run folder\(s\)[^:]*: ([^.]+)\.", report)
        summary = f"{runs.group(1)} runs: {runs.group(2)}" if runs else ""
        index.append(f"| [{title}]({folder.name}/index.md) | {about} | {summary} |")
        nav.append((title, f"{folder.name}/index.md"))
    with mkdocs_gen_files.open("results/index.md", "w") as f:
        f.write("\n".join([*index, ""]))
    return nav


def write_nav(path: str, items: Iterable[tuple[str, str]]) -> None:
    with mkdocs_gen_files.open(path, "w") as f:
        f.writelines(f"* [{title}]({file})\n" for title, file in items)


def main() -> None:
    gym.register_envs(ddpg_envs)
    clips = media().get("clips", {})
    pages = env_pages(clips)
    with mkdocs_gen_files.open("envs/index.md", "a") as f:
        f.write(overview_table(pages))
    with mkdocs_gen_files.open("envs/pixels.md", "a") as f:
        f.write(pixel_table())
    with mkdocs_gen_files.open("planner.md", "a") as f:
        f.write(planner_tables())
    with mkdocs_gen_files.open("envs/versions.md", "w") as f:
        f.write(versions_page())
    write_nav(
        "envs/SUMMARY.md",
        [
            ("Overview", "index.md"),
            *((title, file) for title, file, _ in pages),
            ("Pixels", "pixels.md"),
            ("Environment versions", "versions.md"),
        ],
    )
    write_nav("results/SUMMARY.md", [("Overview", "index.md"), *results_pages()])


main()

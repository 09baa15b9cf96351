"""``steer evaluate ENV_ID``: a policy from every start of the validation grid (:mod:`sim.gym.evaluate`).

``--policy reference`` (the race's Table 5.5.2 policy), ``random`` (uniform actions, seeded by
``--seed``) or a policy file written by ``steer race|caravan learn`` (``policy.json``: its grid reads
the raw observation). Prints every start's outcome and the shares with 95 % Wilson intervals, and
writes ``evaluation.md`` and ``evaluation.json`` into ``--out``.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from learners.errors import InputError
from sim.commands.common import add_run_options, say, subcommand, wrote


def _policy(name: str, env: Any, seed: int) -> Callable[[Any], Any]:
    """The policy ``--policy`` names, for ``env`` (a ``gym.make`` env)."""
    base = env.unwrapped
    if name == "random":
        env.action_space.seed(seed)
        return lambda obs: env.action_space.sample()
    raw = getattr(base, "observation_kind", "raw") == "raw" and not getattr(base, "continuous", False)
    if name == "reference":
        if not hasattr(base, "track") or not hasattr(base, "actions") or not raw:  # not the lap's env
            raise InputError("--policy reference: the race's Table 5.5.2 policy needs a race env with raw "
                             "(d, v) observations and discrete actions")
        from sim.race.handcrafted import TablePolicy, reference_actions

        return TablePolicy(base.grid, reference_actions(base.actions))
    from learners.policy import Policy

    path = Path(name)
    if not path.is_file():
        raise InputError(f"--policy {name}: not 'reference', 'random' or a policy file")
    policy = Policy.load(path)
    n = int(getattr(env.action_space, "n", -1))
    if not raw or len(policy.actions.values) != n:
        raise InputError(f"--policy {path}: a policy of {len(policy.actions.values)} actions on raw "
                         f"observations; the env has {env.action_space}")
    return policy.controller("smallest-nudge" if hasattr(base, "track") else "lowest-index")


def cmd_evaluate(args: argparse.Namespace) -> int:
    """Evaluate, print, write the files."""
    import gymnasium as gym

    import sim.gym  # noqa: F401 - registers the envs
    from sim.atomic import write_text
    from sim.gym.evaluate import evaluate
    from sim.report import table_lines

    if args.env_id not in gym.registry or not args.env_id.startswith("steer/"):
        raise InputError(f"{args.env_id!r}: not a Steer env id; choose from "
                         f"{', '.join(sorted(sim.gym.ENV_IDS))}")
    kwargs = {"model": args.model} if args.model else {}
    env = gym.make(args.env_id, **kwargs)
    result = evaluate(_policy(args.policy, env, args.seed), args.env_id, **kwargs)
    rows = [[str(r.index), ", ".join(f"{k} = {v:.3g}" for k, v in r.start.items()), r.outcome, str(r.steps),
             f"{r.episode_return:+g}", "yes" if r.feasible else "no"] for r in result.results]
    lines = [f"# steer evaluate {args.env_id} --policy {args.policy}", "",
             *[f"- {x}" for x in result.lines()], "",
             *table_lines(["start", "where", "outcome", "steps", "return", "feasible"], rows), ""]
    files = [write_text(args.out / "evaluation.md", "\n".join(lines)),
             write_text(args.out / "evaluation.json", json.dumps(result.to_dict(), allow_nan=False) + "\n")]
    for line in result.lines():
        say(line)
    wrote(files)
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """``steer evaluate``."""
    p = subcommand(sub, "evaluate", "a policy from every start of an env's validation grid, with intervals",
                   cmd_evaluate)
    p.add_argument("env_id", metavar="ENV_ID", help="a registered id, e.g. steer/Race-v0")
    p.add_argument("--policy", default="reference",
                   help="reference (race: Table 5.5.2), random, or a policy file (policy.json)")
    p.add_argument("--model", default=None, help="vehicle model (default: the id's)")
    add_run_options(p, "evaluate")

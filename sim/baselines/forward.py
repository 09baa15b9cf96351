"""A trained SB3 network as a plain numpy forward pass: what a game would run to decide.

SB3's ``model.predict`` wraps the network in checks, tensor conversion and torch's dispatch; a
game embeds the weights and multiplies. :func:`numpy_policy` reads the acting network's
``Linear`` layers and activations (DQN: the Q network; PPO: the policy MLP and the action head,
the value head left out) into float32 arrays and returns obs → argmax of the output, the
greedy (deterministic) action, the same as ``predict(obs, deterministic=True)``: the baselines
count the starts where they agree.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

Layer = tuple[np.ndarray, np.ndarray, str]  # (W [out × in], b, activation after it: relu | tanh | "")


def layers_of(modules: Iterable[Any]) -> list[Layer]:
    """``Linear`` weights and the activation that follows each, from a sequence of torch modules."""
    import torch

    out: list[Layer] = []
    for m in modules:
        if isinstance(m, torch.nn.Linear):
            out.append((m.weight.detach().cpu().numpy().astype(np.float32),
                        m.bias.detach().cpu().numpy().astype(np.float32), ""))
        elif isinstance(m, torch.nn.ReLU | torch.nn.Tanh) and out:
            w, b, _ = out[-1]
            out[-1] = (w, b, "relu" if isinstance(m, torch.nn.ReLU) else "tanh")
        elif isinstance(m, torch.nn.Sequential):
            out.extend(layers_of(m))
        elif not isinstance(m, torch.nn.Flatten | torch.nn.Identity):
            raise TypeError(f"numpy forward pass: no rule for {type(m).__name__}")
    return out


def forward(layers: list[Layer], x: np.ndarray) -> np.ndarray:
    """The output of ``layers`` at ``x``: x ← act(W·x + b) layer by layer."""
    for w, b, act in layers:
        x = w @ x + b
        if act == "relu":
            x = np.maximum(x, 0.0)
        elif act == "tanh":
            x = np.tanh(x)
    return x


def numpy_policy(model: Any, algo: str) -> Callable[[np.ndarray], int]:
    """The greedy action (obs → int) by a numpy forward pass of the acting network (``dqn`` or ``ppo``)."""
    policy = model.policy
    if algo == "dqn":
        layers = layers_of([policy.q_net.q_net])
    else:
        layers = layers_of([policy.mlp_extractor.policy_net, policy.action_net])

    def act(obs: np.ndarray) -> int:
        return int(np.argmax(forward(layers, np.asarray(obs, dtype=np.float32).reshape(-1))))
    return act

"""In-process task results are handed over as objects, packed only to cross a process or be kept (#13)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.tasks.executors import InProcess, Packing, Processes
from sim.tasks.store import Runner, TaskStore


@dataclass(frozen=True)
class Box:
    """A result that is not a dict of arrays."""

    index: int
    x: np.ndarray


PACKED: list[int] = []  # the boxes packed in this process


def boxed(arg: int, seed) -> Box:  # noqa: ANN001
    return Box(arg, np.random.default_rng(seed).standard_normal(2))


def pack_box(box: Box) -> dict:
    PACKED.append(box.index)
    return {"index": box.index, "x": box.x}


def unpack_box(arrays: dict, arg: int) -> Box:
    assert int(arrays["index"]) == arg
    return Box(arg, np.asarray(arrays["x"]))


BOXES = Packing(pack_box, unpack_box)


def _map(executor, store=None) -> list[Box]:  # noqa: ANN001
    return Runner(executor, store, progress=False).map(boxed, [0, 1, 2], seed=5, key="k", packing=BOXES)


def _same(a: list[Box], b: list[Box]) -> bool:
    pairs = zip(a, b, strict=True)
    return [r.index for r in a] == [r.index for r in b] and all(np.array_equal(r.x, s.x) for r, s in pairs)


def test_in_memory__inprocess_hands_the_objects_over_unpacked():
    PACKED.clear()
    got = _map(InProcess())
    assert [type(r) for r in got] == [Box] * 3 and PACKED == []


def test_in_memory__packed_only_to_be_kept_and_the_kept_come_back_equal(tmp_path):
    PACKED.clear()
    first = _map(InProcess(), TaskStore(tmp_path, "demo", {"n": 3}, resume=False))
    assert PACKED == [0, 1, 2]  # once each, for the store
    again = _map(InProcess(), TaskStore(tmp_path, "demo", {"n": 3}, resume=True))
    assert PACKED == [0, 1, 2]  # all three kept: none ran (or was packed) again
    assert _same(first, again) and [type(r) for r in again] == [Box] * 3


def test_in_memory__processes_give_the_inprocess_objects():
    assert _same(_map(Processes(2)), _map(InProcess()))

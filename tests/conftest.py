"""Test layout: ``tests/`` mirrors the packages (``tests/sim/caravan/`` tests ``sim/caravan/``, ...).

Shared helper modules (``command_helpers``, ``executors_helpers``, ``scenario_specs``,
``tabular_mdp``, ``golden_outputs``) sit here at the top of ``tests/`` and are imported by their
plain names from test files in any folder, so this folder is put on ``sys.path`` before any test
module is imported (pytest's default "prepend" import mode only adds each test file's own folder).

Under that import mode every test file is a top-level module named by its basename, so basenames
must be unique across ``tests/``: each keeps its area as a prefix (``test_caravan__physics.py``).
"""

import sys
from pathlib import Path

HERE = str(Path(__file__).resolve().parent)
REPO = str(Path(__file__).resolve().parents[1])
if HERE not in sys.path:
    sys.path.insert(0, HERE)
# tests/sim and tests/learners (folders without __init__.py) would otherwise be found as namespace
# packages named sim and learners before the editable install's finder runs: the checkout goes first.
if REPO in sys.path:
    sys.path.remove(REPO)
sys.path.insert(0, REPO)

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
if HERE not in sys.path:
    sys.path.insert(0, HERE)

"""Fixtures of the runner tests: the test policies, and one exported folder per language."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
from runners_harness import LANGS, policy_files, require

from learners.runners.export import export


@pytest.fixture(scope="session")
def policies(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    return policy_files(tmp_path_factory.mktemp("policies"))


@pytest.fixture(scope="session")
def exported(tmp_path_factory: pytest.TempPathFactory, policies: dict[str, Path]) -> Callable[[str], Path]:
    """lang -> a folder exported from the race policy (built on its first run, then reused)."""
    folders: dict[str, Path] = {}

    def get(lang: str) -> Path:
        assert lang in LANGS
        require(lang)
        if lang not in folders:
            out = tmp_path_factory.mktemp("export") / lang
            export(policies["race"], lang, out)
            folders[lang] = out
        return folders[lang]
    return get

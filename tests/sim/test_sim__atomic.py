import json

import pytest

from sim import atomic


def test_write_json__stable_bytes(tmp_path):
    a = atomic.write_json(tmp_path / "a.json", {"b": 1, "a": [1.5, 2]})
    b = atomic.write_json(tmp_path / "b.json", {"a": [1.5, 2], "b": 1})
    assert a.read_bytes() == b.read_bytes()
    assert json.loads(a.read_text()) == {"a": [1.5, 2], "b": 1}


def test_atomic_path__interrupted_write_keeps_the_old_file(tmp_path):
    target = tmp_path / "out.txt"
    atomic.write_text(target, "good")
    with pytest.raises(RuntimeError), atomic.atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("interrupted")
    assert target.read_text() == "good"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.txt"]


def test_write_json__rejects_nan(tmp_path):
    with pytest.raises(ValueError):
        atomic.write_json(tmp_path / "x.json", {"a": float("nan")})
    assert not list(tmp_path.iterdir())


def test_write_text__ordinary_permissions(tmp_path):
    import os
    path = atomic.write_text(tmp_path / "p.txt", "x")
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask

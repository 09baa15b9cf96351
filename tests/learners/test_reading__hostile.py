"""Reading user files in bounded memory and time (issue 19, cases 1 and 7): learners.reading."""

import gzip
import os
import zlib

import pytest
from command_helpers import one_line_error_with, run, run_bounded

from learners.errors import InputError
from learners.reading import LIMITS, gunzip, parse_json, read_bytes, read_json


def test_reading__folder_is_named_a_folder(tmp_path):
    with pytest.raises(InputError, match="is a folder, not a policy file"):
        read_bytes(tmp_path, "policy")


def test_reading__fifo_refused_at_once(tmp_path):
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="not a regular file"):
        read_bytes(fifo, "policy")


def test_reading__device_refused():
    with pytest.raises(InputError, match="not a regular file"):
        read_bytes("/dev/zero", "record")


def test_reading__size_cap(tmp_path, monkeypatch):
    monkeypatch.setitem(LIMITS, "policy", 100)
    big = tmp_path / "big.json"
    big.write_bytes(b" " * 101)
    with pytest.raises(InputError, match="over the 100 B limit of a policy file"):
        read_bytes(big, "policy")


def test_reading__gzip_bomb_stops_at_the_cap(monkeypatch):
    monkeypatch.setitem(LIMITS, "record", 1000)
    bomb = gzip.compress(b"{" + b" " * 10**6 + b"}")
    with pytest.raises(InputError, match="decompresses to over the 1000 B limit"):
        gunzip(bomb, "record", "r.json.gz")


def test_reading__deep_and_huge_json_is_bad_input():
    for text in ("[" * 100_000 + "]" * 100_000, "[" * 100 + "]" * 100, "1" * 5000):
        with pytest.raises(InputError):
            parse_json(text, "x.json")
    assert parse_json("[1e400]", "x.json") == [float("inf")]  # callers check finiteness
    assert parse_json("[" * 64 + "]" * 64, "x.json") is not None  # 64 levels, as the policy runners count
    with pytest.raises(InputError, match="nested more than 64 levels deep"):
        parse_json("[" * 65 + "]" * 65, "x.json")
    with pytest.raises(InputError, match="NaN is not allowed"):
        parse_json("[NaN]", "x.json")


def test_reading__gzip_json_read_once(tmp_path):
    path = tmp_path / "r.json.gz"
    path.write_bytes(gzip.compress(b'{"a": [1, 2]}'))
    assert read_json(path, "record") == {"a": [1, 2]}


@pytest.mark.parametrize("argv", [["policy", "show", "/dev/zero"], ["render", "/dev/zero"],
                                  ["scenario", "check", "/dev/zero"]])
def test_reading__dev_zero_is_one_line_in_bounded_memory(argv):
    status, err = run_bounded(argv)
    assert status == 2 and err.count("\n") == 1 and "not a regular file" in err, err


def test_reading__fifo_policy_record_scenario(tmp_path, capsys):
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    for argv in (["policy", "show", fifo], ["render", fifo], ["scenario", "check", fifo]):
        assert run([str(a) for a in argv]) == 2
        one_line_error_with(capsys, "not a regular file")


def test_reading__folder_as_policy_says_folder(tmp_path, capsys):
    assert run(["policy", "show", str(tmp_path)]) == 2
    one_line_error_with(capsys, "is a folder")


def test_reading__gzip_bomb_record_bounded(tmp_path):
    bomb = tmp_path / "bomb.json.gz"
    packer = zlib.compressobj(9, zlib.DEFLATED, 31)  # gzip framing
    chunk = b" " * 2**20
    bomb.write_bytes(packer.compress(b"{") + b"".join(packer.compress(chunk) for _ in range(256))
                     + packer.compress(b"}") + packer.flush())  # 256 MiB of JSON in about 250 kB
    status, err = run_bounded(["render", bomb, "--out", tmp_path / "o.gif"])
    assert status == 2 and err.count("\n") == 1 and "limit" in err, err


def test_reading__deep_json_policy_and_record(tmp_path, capsys):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 100_000 + "]" * 100_000)
    for argv in (["policy", "show", deep], ["render", deep, "--out", tmp_path / "o.gif"]):
        assert run([str(a) for a in argv]) == 2
        one_line_error_with(capsys, "deep")


def test_reading__deep_and_long_toml(tmp_path, capsys):
    deep = tmp_path / "deep.toml"
    deep.write_text("x = " + "[" * 5000 + "]" * 5000 + "\n")
    head = 'kind = "track"\nname = "t"\n[[pieces]]\nkind = "straight"\nlength = 1'
    long = tmp_path / "long.toml"
    long.write_text(head + "0" * 400 + "\n")
    longf = tmp_path / "longf.toml"
    longf.write_text(head + "0" * 400 + ".0\n")
    for path in (deep, long, longf):
        assert run(["scenario", "check", str(path)]) == 2
        one_line_error_with(capsys, str(path))


def test_reading__long_numbers_in_policy(tmp_path, capsys):
    from command_helpers import small_policy

    path = small_policy(tmp_path)
    text = path.read_text()
    for i, (old, new) in enumerate([("1.0", "1" + "0" * 400), ("1.0", "1" + "0" * 400 + ".0"),
                                    ("0.25", "1" + "0" * 5000)]):
        bad = tmp_path / f"bad{i}.json"
        bad.write_text(text.replace(old, new, 1))
        assert run(["policy", "show", str(bad)]) == 2, new[:20]
        one_line_error_with(capsys, str(bad))

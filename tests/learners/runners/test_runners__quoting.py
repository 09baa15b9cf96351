"""The quoting functions, tried on every language's metacharacters by that language's own toolchain."""

import string
import subprocess

import pytest
from hostile_names import NAMES
from runners_harness import TIMEOUT, require

from learners.runners.quoting import c_string, cs_string, gd_string, js_string, markdown, sh, visible

SAFE = set(string.printable) - set("\t\n\r\x0b\x0c")


def _hex(text: str) -> str:
    return text.encode("utf-8").hex()


def _run(command: list[str], cwd, **kw) -> str:
    done = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=TIMEOUT, check=False,
                          **kw)
    assert done.returncode == 0, (command, done.stdout[-2000:], done.stderr[-2000:])
    return done.stdout


def test_quoting__visible_leaves_no_control_character_and_keeps_printable_text():
    for name in NAMES:
        shown = visible(name)
        assert all(ch == " " or ch.isprintable() for ch in shown), repr(shown)
        assert shown.encode("unicode_escape").decode().count("\\\\") >= name.count("\\")
    assert visible("φ Ψ Δα ° m/s") == "φ Ψ Δα ° m/s"
    assert visible("a\x1b[31m\\") == "a\\x1b[31m\\\\"
    assert visible("\u202e\U000e0001") == "\\u202e\\U000e0001"


def test_quoting__markdown_escapes_every_punctuation_character():
    for name in NAMES:
        text = markdown(name)
        assert "\n" not in text and all(ch == " " or ch.isprintable() for ch in text)
        i = 0
        while i < len(text):  # every ASCII punctuation character is the second of a backslash pair
            if text[i] == "\\":
                assert i + 1 < len(text) and text[i + 1] in string.punctuation, (name, text)
                i += 2
                continue
            assert text[i] not in string.punctuation, (name, text, i)
            i += 1
    assert markdown("| a |") == "\\| a \\|"


def test_quoting__sh_words_read_back_in_the_shell_and_run_nothing(tmp_path):
    canary = tmp_path / "canary"
    names = [n.replace("@CANARY@", str(canary)) for n in NAMES]
    script = "".join(f"printf '%s\\n' {sh(n)}\n# comment: {sh(n)}\n" for n in names)
    assert all(line.startswith(("printf", "#")) for line in script.splitlines())
    out = _run(["sh", "-c", script], tmp_path)
    assert out.splitlines() == [visible(n) for n in names]
    assert not canary.exists()


PROGRAMS = {
    "c": ("strings.c", "#include <stdio.h>\n{decls}\nint main(void) {{\n{body}    return 0;\n}}\n",
          "static const unsigned char s{i}[] = {lit};\n",
          '    for (size_t k = 0; k + 1 < sizeof s{i}; k++) printf("%02x", s{i}[k]);\n    printf("\\n");\n'),
    "cs": ("strings.cs", "using System; using System.Text;\nstatic class P {{\n{decls}"
           "    static void Main() {{\n{body}    }}\n}}\n",
           "    static readonly string s{i} = {lit};\n",
           '        Console.Write(BitConverter.ToString(new UTF8Encoding(false).GetBytes(s{i}))'
           '.Replace("-", "").ToLowerInvariant() + "\\n");\n'),
    "gd": ("strings.gd", "extends SceneTree\n\n{decls}\n\nfunc _init():\n{body}\tquit(0)\n",
           "const s{i} = {lit}\n", "\tprint(s{i}.to_utf8().hex_encode())\n"),
    "js": ("strings.mjs", "{decls}\n{body}", "const s{i} = {lit};\n",
           'process.stdout.write(Buffer.from(s{i}, "utf8").toString("hex") + "\\n");\n'),
}
QUOTE = {"c": c_string, "cs": cs_string, "gd": gd_string, "js": js_string}


def _literals_program(lang: str, names: list[str]) -> tuple[str, str]:
    file, template, decl, use = PROGRAMS[lang]
    decls = "".join(decl.format(i=i, lit=QUOTE[lang](n)) for i, n in enumerate(names))
    body = "".join(use.format(i=i) for i in range(len(names)))
    return file, template.format(decls=decls, body=body)


@pytest.mark.parametrize("lang", sorted(QUOTE))
def test_quoting__string_literals_compile_to_the_same_text(lang, tmp_path):
    require(lang)
    names = list(NAMES)
    for name in names:  # printable ASCII only: nothing can end a comment line or a Markdown code span
        assert set(QUOTE[lang](name)) <= SAFE or lang == "gd", name
        assert "`" not in QUOTE[lang](name) and "\n" not in QUOTE[lang](name)
    file, text = _literals_program(lang, names)
    (tmp_path / file).write_text(text, encoding="utf-8")
    run = {"c": [["cc", "-std=c99", "-Wall", "-Werror", "-o", "p", file], ["./p"]],
           "cs": [["mcs", "-nologo", "-out:p.exe", file], ["mono", "p.exe"]],
           "gd": [["godot3-server", "--no-window", "-s", file]],
           "js": [["node", file]]}[lang]
    out = ""
    for command in run:
        out = _run(command, tmp_path, env={"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "LANG": "en"})
    lines = out.splitlines()[-len(names):] if lang == "gd" else out.splitlines()  # Godot's banner first
    assert lines == [_hex(n) for n in names]

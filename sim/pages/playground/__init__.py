"""The run page's live panel: the policy driving the kinematic model in the browser, and learning on.

The panel's scripts are plain ES modules beside this file (``models.js``, ``session.js``,
``playground.js``) and the exported learner (``learners/runners/learner.js``). A page opened
from disk may neither fetch files nor load module files (``file://`` is its own origin), so
:func:`panel` puts them into the page itself: each module's body in its own function scope, its
``import { A } from "./x.js"`` lines read from the scope of ``x.js``. The data (the model, the
policies, the starts) comes from :func:`sim.runtime.playground.data`, as JSON in the page.
"""

from __future__ import annotations

import functools
import json
import re
from pathlib import Path

from learners.errors import InputError
from learners.policy import Policy
from learners.runners import source

HERE = Path(__file__).resolve().parent
MODULES = ("learner.js", "models.js", "session.js", "playground.js")  # in dependency order
_IMPORT = re.compile(r'^import \{([^}]*)\} from "\./([a-z_]+)\.js";\n', re.MULTILINE)
_EXPORT = re.compile(r"^export (?:async )?(?:class|function|const|let) ([A-Za-z_$][\w$]*)", re.MULTILINE)


def _path(name: str) -> Path:
    return source(name) if name == "learner.js" else HERE / name


def _scope(name: str) -> str:
    return "__" + name.removesuffix(".js")


@functools.cache
def bundle() -> str:
    """The modules as one script: ``const __models = (() => { …; return { RaceModel, … }; })();``."""
    parts = []
    for name in MODULES:
        text = _path(name).read_text(encoding="utf-8")
        names = _EXPORT.findall(text)
        body = _IMPORT.sub(lambda m: f"const {{{m.group(1)}}} = __{m.group(2)};\n", text)
        body = re.sub(r"^export ", "", body, flags=re.MULTILINE)
        parts.append(f"const {_scope(name)} = (() => {{\n{body}\nreturn {{ {', '.join(names)} }};\n}})();\n")
    return "".join(parts)


PANEL = """<section id="playground" class="playground">
<h2>Playground: drive the policy, watch it learn</h2>
<p class="note">The {what} on the thesis's kinematics, in this page. Click {click} to start there;
play, pause and
speed ×1–×50 drive the learnt policy. "keep learning" lets the run-time learner (steer learner export)
go on learning from the experiment's start, episode after episode; "reset" empties the table, to
learn the task from nothing. The table shows the greedy action of every state (faded: never visited).</p>
<div class="pg-controls">
<button type="button" data-act="play">play</button>
<button type="button" data-act="pause">pause</button>
<label>speed <select data-act="speed"><option value="1">×1</option><option value="5">×5</option>
<option value="10">×10</option><option value="50">×50</option></select></label>
<label><input type="checkbox" data-act="learn"> keep learning</label>
<button type="button" data-act="reset">reset</button>
<button type="button" data-act="validate">validate</button>
</div>
<canvas width="720" height="400" aria-label="the {what}"></canvas>
<p class="pg-status" aria-live="polite"></p>
<table class="pg-policy"></table>
<style>
.playground canvas {{ border: 1px solid #ccc; max-width: 100%; display: block; margin: 0.5em 0; }}
.pg-controls button, .pg-controls label {{ margin-right: 0.6em; }}
table.pg-policy td {{ cursor: pointer; text-align: center; padding: 0.2em 0.5em; }}
</style>
<script type="application/json" id="steer-playground-data">{data}</script>
<script type="module">
{bundle}
__playground.mount(document.getElementById("playground"),
                   JSON.parse(document.getElementById("steer-playground-data").textContent));
</script>
</section>
"""


def panel(out_dir: Path) -> str:
    """The panel for the run folder ``out_dir`` ("" without a race or caravan policy it can show)."""
    from sim.runtime.playground import data

    path = Path(out_dir) / "policy.json"
    if not path.is_file():
        return ""
    try:
        found = data(Policy.load(path))
    except InputError:
        return ""
    if found is None:
        return ""
    race = found["task"] == "race"
    # inside <script>: no "<" (so no "</script>" nor "<!--"), ">" or "&" reaches the HTML parser
    text = json.dumps(found, sort_keys=True)
    text = text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    return PANEL.format(what="car on its track" if race else "reversing car and caravan",
                        click="the track or a cell of the table" if race else "a cell of the table",
                        data=text, bundle=bundle())


def insert(page: str, out_dir: Path) -> str:
    """``page`` with the panel before its policy table (else its report, else at the end), if it has one."""
    block = panel(out_dir)
    if not block:
        return page
    for mark in ('<section id="policy">', '<section id="report">', "</body>"):
        if mark in page:
            head, _, tail = page.partition(mark)
            return head + block + "\n" + mark + tail
    return page + block

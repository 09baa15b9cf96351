"""Names a malicious or careless policy file holds: each language's metacharacters and control bytes.

``CANARY`` stands for a file a successful injection would create; the tests substitute a path.
"""

from __future__ import annotations

CANARY = "@CANARY@"

NAMES = [
    # sh: a newline ends the comment it is pasted into; quotes, substitutions, separators
    f"d\ntouch {CANARY}\n#",
    f"d\rtouch {CANARY}",
    f"$(touch {CANARY})",
    f"`touch {CANARY}`",
    f"'; touch {CANARY}; echo '",
    f"\"; touch {CANARY}; echo \"",
    f"d; touch {CANARY} & | > < ~ * ? [a] {{b}} ! # %",
    # C, C#, GDScript, JavaScript: string and comment ends, escapes, trigraphs, templates, tags
    f'"; system("touch {CANARY}"); //',
    "*/ int x = 1; /*",
    "??= ??/ ??' ??( ??) ??! ??< ??> ??-",
    "\\ \\\\ \\n \\x41 \\101 \\u0041 \\U00000041",
    f"${{require('child_process').execSync('touch {CANARY}')}}",
    "</script><script>alert(1)</script>",
    "\u2028\u2029 line separators",
    "%s %d %n %x {0} {{}} $var",
    # HTML and Markdown
    "<b>bold</b> &amp; &lt; <img src=x onerror=alert(1)>",
    "| injected | row |\n| --- | --- |",
    "[link](javascript:alert(1)) ![img](x) <javascript:alert(1)>",
    "```\nfence\n```",
    "# heading * list _em_ **strong** ~~del~~ > quote",
    "www.example.com http://example.com",
    # control bytes and other invisible characters
    "\x1b[31mred\x1b[0m\x1b]0;title\x07",
    "\x00nul \x08bs \x7fdel \x9bcsi \x85nel",
    "\u202eevil\u202c \u2066isolate\u2069 \u200bzero\u200d\ufeffbom",
    "tab\there\vvt\fff",
    # plain non-ASCII that must come through unchanged
    "φ Ψ Δα ° m/s",
    "𝑥 😀 \U0001f600 汉字 ﾊﾝｶｸ",
    "",
]

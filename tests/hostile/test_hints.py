"""Every diagnostic says how to fix it: no construction in mpc/ leaves its hint out.

Two checks that cannot pass vacuously: a scan of mpc/'s source for constructions of a
Diagnostic (directly, through `SomeError.of`, or through the wrappers that take a hint
argument) whose hint is missing, None or a bare `did_you_mean(...)` (None when nothing is
close); and every diagnostic printed by the golden command lines and validate inputs carries
a hint (`= help:` in text, a non-null "hint" in JSON)."""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# Wrappers that build a Diagnostic from (code, message, where, hint): scene.py's context,
# lower/params.py's Build.error, read_xml's error, strictload's _refuse.
WRAPPERS = {"error": 3, "diagnostic": 3, "_refuse": 3}


def hintless(source: str) -> tuple[int, list[int]]:
    """(constructions seen, lines of those without a hint) in one module's source."""
    seen, missing = 0, []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Call):
            continue
        func = ast.unparse(node.func)
        name = func.rsplit(".", 1)[-1]
        if name == "Diagnostic" or (name == "of" and func[:-3].endswith("Error")):
            index = 3
        elif name in WRAPPERS and func not in ("pb.error",) and not func.startswith("log"):
            index = WRAPPERS[name]
        else:
            continue
        keywords = {k.arg: k.value for k in node.keywords}
        if any(isinstance(a, ast.Starred) for a in node.args) or None in keywords:
            continue  # *args / **kwargs: the callee's own construction is scanned
        seen += 1
        hint = node.args[index] if len(node.args) > index else keywords.get("hint")
        bare = isinstance(hint, ast.Call) and ast.unparse(hint.func).endswith("did_you_mean")
        if hint is None or bare or (isinstance(hint, ast.Constant) and hint.value is None):
            missing.append(node.lineno)
    return seen, missing


def test_the_scan_flags_a_missing_hint():
    src = ("Diagnostic(C, 'm', s)\nDiagnostic(C, 'm', s, 'fix it')\nRunError.of(C, 'm')\n"
           "SceneError.of(C, 'm', hint=None)\nb.error(C, 'm', s, hint=did_you_mean(w, ws))\n"
           "b.error(C, 'm', s, did_you_mean(w, ws) or 'one of a, b')\n")
    assert hintless(src) == (6, [1, 3, 4, 5])


def test_no_diagnostic_in_mpc_lacks_a_hint():
    seen, missing = 0, []
    for path in sorted((ROOT / "mpc").rglob("*.py")):
        n, lines = hintless(path.read_text())
        seen += n
        missing += [f"{path.relative_to(ROOT)}:{line}" for line in lines]
    assert seen > 150, seen  # the scan does find mpc's constructions (177 when written)
    assert missing == []


HEAD = re.compile(r"^(?:\S*: )?(?:error|warning|note)\[(MPC\d+)\]")


def _text_findings(text: str) -> list[tuple[str, bool]]:
    found: list[tuple[str, bool]] = []
    for line in text.splitlines():
        head = HEAD.match(line)
        if head:
            found.append((head.group(1), False))
        elif found and line.lstrip().startswith("= help:"):
            found[-1] = (found[-1][0], True)
        elif found and (line.startswith("--- ") or line.startswith("{")):
            found.append(("", True))  # the end of a block: a later help is not this one's
    return [f for f in found if f[0]]


def _json_findings(text: str) -> list[tuple[str, bool]]:
    found = []
    for match in re.finditer(r"^(?:\{|\[).*?^(?:\}|\])$", text, re.S | re.M):
        try:
            data = json.loads(match.group(0))
        except ValueError:
            continue
        stack = [data]
        while stack:
            item = stack.pop()
            if isinstance(item, dict):
                if isinstance(item.get("code"), str) and "hint" in item and "message" in item:
                    found.append((item["code"], bool(item["hint"])))
                stack += list(item.values())
            elif isinstance(item, list):
                stack += item
    return found


def test_every_golden_diagnostic_has_a_hint():
    found = []
    for path in sorted((ROOT / "tests" / "golden").rglob("*.expected")):
        text = path.read_text()
        found += [(path.name, *f) for f in _text_findings(text) + _json_findings(text)]
    assert len(found) > 200, len(found)
    assert [f"{name}: {code}" for name, code, has in found if not has] == []

"""The documentation build's hook (tools/mkdocs_hooks.py): Sphinx roles in docstrings become code."""

from __future__ import annotations

import importlib.util

from conftest import REPO

_spec = importlib.util.spec_from_file_location("mkdocs_hooks", REPO / "tools" / "mkdocs_hooks.py")
assert _spec is not None and _spec.loader is not None
hooks = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(hooks)


def test_a_role_becomes_the_code_it_marks_and_a_tilde_its_last_component() -> None:
    html = ("<p>:func:<code>hydrocreep.api.judge</code> and :class:<code>~hydrocreep.gate.results.DesignJudgement</code>, "
            ":py:meth:<code>~a.B.c</code>; plain <code>x</code> and a :note: stay</p>")
    assert hooks.without_roles(html) == ("<p><code>hydrocreep.api.judge</code> and <code>DesignJudgement</code>, "
                                         "<code>c</code>; plain <code>x</code> and a :note: stay</p>")


def test_the_hook_is_the_sites() -> None:
    assert "tools/mkdocs_hooks.py" in (REPO / "mkdocs.yml").read_text()

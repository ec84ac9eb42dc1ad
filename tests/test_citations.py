"""Every citation in the code, the tests and the README resolves inside the repository: to the
paper's equations, or to a section of docs/derivations.md that exists."""

from __future__ import annotations

import re

from conftest import REPO

SOURCES = [*REPO.glob("hydrocreep/**/*.py"), *REPO.glob("tests/*.py"), REPO / "README.md", *REPO.glob("docs/*.md")]


def test_every_document_named_is_in_the_repository() -> None:
    """A markdown document the code, the tests or the docs name is one of the repository's
    (README.md, docs/derivations.md); notes kept outside it are not cited. The only other
    names are the files the tests write, as paths joined to a temporary folder."""
    ours = {path.name for path in REPO.rglob("*.md") if not {".git", ".ci", "build"} & set(path.parts)}
    for path in SOURCES:
        text = path.read_text(encoding="utf-8")
        written = set(re.findall(r'/ "([\w-]+\.md)"', text))
        named = set(re.findall(r"(?<![\w.-])([\w-]+\.md)\b", text))
        assert named - written <= ours, (path, sorted(named - written - ours))
        if path.name != "test_citations.py":  # the one place that spells the folder, to refuse it
            assert "shared/notes" not in text, path


def test_cited_sections_of_the_derivations_exist() -> None:
    derivations = (REPO / "docs" / "derivations.md").read_text(encoding="utf-8")
    sections = {int(number) for number in re.findall(r"^## (\d+)\. ", derivations, re.MULTILINE)}
    cited = set()
    for path in SOURCES:
        for number in re.findall(r"derivations\.md, section (\d+)", path.read_text(encoding="utf-8")):
            cited.add(int(number))
    assert cited, "no citation found: the pattern is out of date"
    assert cited <= sections, sorted(cited - sections)

"""Every citation in the code, the tests and the README resolves inside the repository: to the
paper's equations, or to a section of docs/derivations.md that exists."""

from __future__ import annotations

import re

from conftest import REPO

SOURCES = [*REPO.glob("hydrocreep/**/*.py"), *REPO.glob("tests/*.py"), REPO / "README.md", *REPO.glob("docs/*.md")]


def test_no_citation_of_notes_outside_the_repository() -> None:
    for path in SOURCES:
        if path.name == "test_citations.py":
            continue
        text = path.read_text(encoding="utf-8")
        assert "model.md" not in text, path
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

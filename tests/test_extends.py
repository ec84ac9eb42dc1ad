"""``extends: base.yaml``: deep merge with the child winning, locations in the right file, cycles."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from conftest import CONFIGS
from hydrocreep.specfile.loader import load_spec
from hydrocreep.specfile.problems import SpecError

BASE = (CONFIGS / "prototype.yaml").read_text()


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_child_overrides_nested_keys_and_replaces_lists(tmp_path: Path) -> None:
    write(tmp_path / "base.yaml", BASE)
    child = write(tmp_path / "variants" / "light.yaml", """\
extends: ../base.yaml
name: light variant
transformer:
  rotor_inertia: 3 g*m^2
  loss_coefficients: {leakage: 1e-9}
operating_points:
  - {name: only, swash_angle: 40 deg, supply_pressure: 12 MPa, load_flow: 30 L/min}
""")
    with pytest.raises(SpecError, match="lies outside the folder"):
        load_spec(child)  # ../ leaves the spec's own folder: only with a root that holds both
    spec = load_spec(child, extends_root=tmp_path).spec
    assert spec.name == "light variant"
    assert spec.transformer.rotor_inertia == 0.003
    assert spec.transformer.loss_coefficients.leakage == 1e-9
    assert spec.transformer.loss_coefficients.viscous == 23500.0  # inherited beside the override
    assert spec.transformer.pistons == 9 and spec.gate.min_margin == 1.1
    assert [p.name for p in spec.operating_points] == ["only"]


def test_inherited_points_keep_their_base_file_locations(tmp_path: Path) -> None:
    base = write(tmp_path / "base.yaml", BASE)
    child = write(tmp_path / "child.yaml", "extends: base.yaml\nname: child\n")
    loaded = load_spec(child)
    assert loaded.point_location(0) == (str(base), 28)


def test_a_mistake_in_the_base_is_reported_in_the_base(tmp_path: Path) -> None:
    base = write(tmp_path / "base.yaml", BASE.replace("piston_diameter: 20 mm", "piston_diameter: 20"))
    child = write(tmp_path / "child.yaml", "extends: base.yaml\nname: child\ntransformer:\n  pistons: 0\n")
    with pytest.raises(SpecError) as caught:
        load_spec(child)
    where = {(p.file, p.line, p.field) for p in caught.value.problems}
    assert where == {(str(base), 9, "transformer.piston_diameter"), (str(child), 4, "transformer.pistons")}


def test_cycles_are_errors_with_the_chain(tmp_path: Path) -> None:
    write(tmp_path / "a.yaml", "extends: b.yaml\nname: a\n")
    write(tmp_path / "b.yaml", "extends: c.yaml\nname: b\n")
    write(tmp_path / "c.yaml", "extends: a.yaml\nname: c\n")
    with pytest.raises(SpecError) as caught:
        load_spec(tmp_path / "a.yaml")
    message = str(caught.value)
    chain = message.split("extends cycle: ")[1].split(" -> ")
    assert [Path(name).name for name in chain] == ["a.yaml", "b.yaml", "c.yaml", "a.yaml"]


def test_self_extension_and_missing_base(tmp_path: Path) -> None:
    write(tmp_path / "self.yaml", "extends: self.yaml\nname: s\n")
    with pytest.raises(SpecError, match="extends cycle"):
        load_spec(tmp_path / "self.yaml")
    write(tmp_path / "orphan.yaml", "name: o\nextends: nowhere.yaml\n")
    with pytest.raises(SpecError) as caught:
        load_spec(tmp_path / "orphan.yaml")
    problem = caught.value.problems[0]
    assert (problem.line, problem.field) == (2, "extends") and "no such file" in problem.message
    write(tmp_path / "number.yaml", "extends: 3\nname: n\n")
    with pytest.raises(SpecError, match="path of a base spec"):
        load_spec(tmp_path / "number.yaml")


def test_extends_never_reads_outside_the_root(tmp_path: Path) -> None:
    secret = write(tmp_path / "secret" / "credentials.yaml", "token: s3cr3t-value-that-must-not-leak\n")
    inside = tmp_path / "designs"
    for base in ("/etc/passwd", "../secret/credentials.yaml", str(secret), "~/x.yaml", "base.yaml\0x"):
        # JSON strings are YAML double-quoted strings: "\u0000" is a real NUL
        child = write(inside / "child.yaml", f"extends: {json.dumps(base)}\nname: child\n")
        with pytest.raises(SpecError) as caught:
            load_spec(child)
        message = str(caught.value)
        assert "s3cr3t" not in message and "root:" not in message
        assert caught.value.problems[0].field == "extends"
    # a link inside the folder that leads out of it is outside too
    (inside / "link.yaml").symlink_to(secret)
    child = write(inside / "child.yaml", "extends: link.yaml\nname: child\n")
    with pytest.raises(SpecError, match="outside"):
        load_spec(child)


def test_a_file_that_is_not_a_spec_is_quoted_only_in_short_excerpts(tmp_path: Path) -> None:
    lines = [f"user{k}: x{'y' * 200}:{k}" for k in range(60)]
    write(tmp_path / "base.yaml", "\n".join(lines) + "\n")
    child = write(tmp_path / "child.yaml", "extends: base.yaml\nname: child\n")
    with pytest.raises(SpecError) as caught:
        load_spec(child)
    problems = caught.value.problems
    assert len(problems) <= 21  # capped, with a line that says how many more
    assert all(len(str(p)) < 400 for p in problems)
    assert "yyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyy" not in str(caught.value)


def test_a_replaced_list_is_located_in_the_child(tmp_path: Path) -> None:
    write(tmp_path / "b.yaml", BASE)
    child = write(tmp_path / "child.yaml", """\
extends: b.yaml
name: child
operating_points:
  - {name: only, swash_angle: 40 deg, supply_pressure: 12 MPa}
""")
    with pytest.raises(SpecError) as caught:
        load_spec(child)
    (problem,) = caught.value.problems
    assert (problem.file, problem.line, problem.field) == (str(child), 4, "operating_points[0].load_flow")

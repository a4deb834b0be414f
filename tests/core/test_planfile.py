"""Plans, orderings and p̂ tables from TOML: every mistake names the file, the key and what was expected."""

from __future__ import annotations

from pathlib import Path

import pytest

from robostack.core import ConfigError
from robostack.core.planfile import load_ordering, load_p_hat, load_plans


def write(tmp_path: Path, text: str, name: str = "file.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_a_plans_file_loads(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        'mission = "goal"\n[plans]\nA = ["a", "b"]\nB = ["c", "b"]\n[implies]\nd = ["b", "goal"]\n',
    )
    plans = load_plans(path)
    assert plans.mission == "goal"
    assert plans.plans == {"A": ("a", "b"), "B": ("c", "b")}
    assert plans.implications()["d"] == {"b", "goal"}
    assert plans.actions == {"a", "b", "c"}


@pytest.mark.parametrize(
    ("text", "key", "expected"),
    [
        ('[plans]\nA = ["a"]\n', "mission", "a non-empty name"),
        ('mission = "g"\n', "plans", "a table of plan name"),
        ('mission = "g"\n[plans]\nA = []\n', "plans.A", "a non-empty list of EA names"),
        ('mission = "g"\n[plans]\nA = ["a", 3]\n', r"plans.A\[1\]", "a non-empty name"),
        ('mission = "g"\n[plans]\nA = ["a", "a"]\n', r"plans.A\[1\]", "each EA once"),
        ('mission = "g"\n[plans]\nA = ["g"]\n', "plans.A", "EA names, not the mission 'g'"),
        ('mission = "g"\nextra = 1\n[plans]\nA = ["a"]\n', "extra", r"only the keys .* \(unknown key\)"),
        ('mission = "g"\nimplies = 3\n[plans]\nA = ["a"]\n', "implies", "a table"),
    ],
)
def test_plans_file_mistakes(tmp_path: Path, text: str, key: str, expected: str) -> None:
    path = write(tmp_path, text, "plans.toml")
    with pytest.raises(ConfigError, match=rf"plans\.toml: {key}: expected {expected}"):
        load_plans(path)


def test_missing_and_malformed_files(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"nope\.toml: expected an existing TOML file"):
        load_plans(tmp_path / "nope.toml")
    with pytest.raises(ConfigError, match=r"bad\.toml: expected valid TOML \(Invalid value"):
        load_ordering(write(tmp_path, "order = [", "bad.toml"))
    with pytest.raises(ConfigError, match="UTF-8"):
        path = tmp_path / "binary.toml"
        path.write_bytes(b"order = ['\xff']")
        load_ordering(path)


def test_ordering_file(tmp_path: Path) -> None:
    assert load_ordering(write(tmp_path, 'order = ["a", "b"]\n')) == ("a", "b")
    with pytest.raises(ConfigError, match=r"order\[1\]: expected each EA once \(duplicate name\), got 'a'"):
        load_ordering(write(tmp_path, 'order = ["a", "a"]\n'))
    with pytest.raises(ConfigError, match="order: expected a list of EA names"):
        load_ordering(write(tmp_path, "\n"))


def test_p_hat_file(tmp_path: Path) -> None:
    assert load_p_hat(write(tmp_path, "a = 0.5\nb = 1\n"), frozenset({"a", "b"})) == {"a": 0.5, "b": 1.0}
    with pytest.raises(ConfigError, match=r"p\.toml: a: expected a probability p̂ in \(0, 1\], got 1.5"):
        load_p_hat(write(tmp_path, "a = 1.5\n", "p.toml"))
    with pytest.raises(ConfigError, match="a: expected a probability"):
        load_p_hat(write(tmp_path, "a = true\n", "p.toml"))
    with pytest.raises(ConfigError, match="c: expected only EAs the plans mention"):
        load_p_hat(write(tmp_path, "a = 0.5\nc = 0.5\n"), frozenset({"a"}))
    with pytest.raises(ConfigError, match="b: expected a p̂ for every EA"):
        load_p_hat(write(tmp_path, "a = 0.5\n"), frozenset({"a", "b"}))

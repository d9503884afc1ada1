"""The YAML reader (arena/config/yamlio/): bounded, strict, located errors; libyaml = pure."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st

import arena
from arena import ConfigError
from arena.batch import load_experiment
from arena.config import load_scenario, load_scenario_text, yamlio
from arena.config.yamlio import YDict, YList, load_file, loads, read_yaml_text

REPO = Path(__file__).resolve().parent.parent
SHIPPED = sorted(p for p in REPO.rglob("*.y*ml")
                 if p.suffix in (".yaml", ".yml") and ".venv" not in p.parts and "out" not in p.parts)
needs_libyaml = pytest.mark.skipif(not yamlio.HAVE_LIBYAML, reason="PyYAML built without libyaml")

SCENARIO = """\
world: {size: [4, 3]}
robots:
  - name: r1
    pose: [1, 1, 0]
    model: {shape: {type: circle, radius: 0.2},
            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}
"""


def _error(text: str, file: str = "t.yaml") -> ConfigError:
    with pytest.raises(ConfigError) as info:
        loads(text, file=file)
    assert info.value.file == file and info.value.line is not None
    return info.value


def snapshot(value):
    """Everything the reader gives: types, values, and the file and line of every key and item."""
    if isinstance(value, YDict):
        return ("map", value.file, value.line, [(repr(k), snapshot(v), value.lines.get(k)) for k, v in value.items()])
    if isinstance(value, YList):
        return ("seq", value.file, value.line, [(snapshot(v), n) for v, n in zip(value, value.lines)])
    return (type(value).__name__, repr(value))


def outcome(text: str, pure: bool):
    try:
        return snapshot(loads(text, file="doc.yaml", pure=pure))
    except ConfigError as exc:
        return ("error", str(exc))


# ------------------------------------------------------------------ libyaml and the pure parser

@needs_libyaml
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(REPO)))
def test_libyaml_reads_every_shipped_file_as_the_pure_parser_does(path):
    text = path.read_text(encoding="utf-8")
    assert outcome(text, pure=False) == outcome(text, pure=True)


def test_shipped_files_found():
    assert len(SHIPPED) >= 40


_keys = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=6) | st.sampled_from(
    ["a", "b", "<<", "=", "~", "null", "yes", "1", "1.5", "-", "? x"])
_scalars = (st.none() | st.booleans() | st.integers() | st.floats() | _keys
            | st.sampled_from(["1e-3", "2024-01-01", "0x1f", "010", "1:30", ".inf", "1_000", "+.5", "0o7",
                               "on", "Off", "~", "", " ", "\t", "a: b", "- x", "#", "'", '"', "\\", "\x85",
                               "\u2028", "\r\n", "é", "\U0001f600"]))


@st.composite
def _documents(draw):
    """YAML text: dumped data in many styles (with aliases for shared values), sometimes mangled."""
    shared = draw(st.lists(st.lists(_scalars, max_size=3) | st.dictionaries(_keys, _scalars, max_size=3),
                           max_size=2))
    leaves = _scalars | (st.sampled_from(shared) if shared else _scalars)
    data = draw(st.recursive(leaves, lambda inner: st.lists(inner, max_size=4)
                             | st.dictionaries(_keys, inner, max_size=4), max_leaves=20))
    text = yaml.safe_dump(data, default_flow_style=draw(st.sampled_from([None, True, False])),
                          default_style=draw(st.sampled_from([None, '"', "'", "|"])),
                          width=draw(st.sampled_from([20, 80, 1000])), indent=draw(st.sampled_from([2, 4])),
                          allow_unicode=draw(st.booleans()), explicit_start=draw(st.booleans()),
                          canonical=draw(st.booleans()))
    for _ in range(draw(st.integers(0, 3))):    # mangle: insert, delete or replace a few characters
        i = draw(st.integers(0, len(text)))
        piece = draw(st.sampled_from([":", ": ", "-", "- ", "[", "]", "{", "}", ",", "&x ", "*x", "!!int ",
                                      "!!str ", "<<: ", "\n", "\n  ", "\t", "#", "'", '"', "?", "|", ">", "%",
                                      "@", "\x00", "\x85", "\ufeff", "\r", "\\", "...", "---"]))
        j = i + draw(st.integers(0, 3))
        text = text[:i] + draw(st.sampled_from([piece, ""])) + text[j:]
    return text


@needs_libyaml
@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_documents())
def test_libyaml_and_pure_agree_on_generated_documents(text):
    assert outcome(text, pure=False) == outcome(text, pure=True)


@needs_libyaml
@settings(max_examples=200, deadline=None)
@given(st.text(max_size=60))
def test_libyaml_and_pure_agree_on_any_text(text):
    assert outcome(text, pure=False) == outcome(text, pure=True)


def test_pure_parser_when_libyaml_is_missing(monkeypatch):
    monkeypatch.setattr(yamlio, "HAVE_LIBYAML", False)
    d = loads("a: {<<: {b: 1}, c: [2]}\n", file="x.yaml")
    assert d == {"a": {"b": 1, "c": [2]}} and d["a"].line_of("c") == 1
    assert "a: cannot read 'x' as an integer" in str(_error("a: !!int x\n"))


# ------------------------------------------------------------------------------------ YAML tags

@pytest.mark.parametrize("text, message", [
    ("a: !!int x\n", "a: cannot read 'x' as an integer (!!int)"),
    ("a: !!float x\n", "a: cannot read 'x' as a number (!!float)"),
    ("a: !!bool maybe\n", "a: cannot read 'maybe' as true or false (!!bool)"),
    ("a: !!timestamp notadate\n", "unsupported YAML tag !!timestamp"),
    ("a: !!timestamp 2024-01-01\n", "unsupported YAML tag !!timestamp"),
    ("a: !!binary aGk=\n", "unsupported YAML tag !!binary"),
    ("a: !!set {x, y}\n", "unsupported YAML tag !!set"),
    ("a: !!omap [{x: 1}]\n", "unsupported YAML tag !!omap"),
    ("a: !foo 1\n", "unsupported YAML tag !foo"),
    ("a: !!python/object:os.system x\n", "unsupported YAML tag !!python/object:os.system"),
    ("a: !!str [1]\n", "!!str needs a single value, found a list"),
    ("a: !!map [1]\n", "!!map needs a mapping, found a list"),
    ("a: !!seq x\n", "!!seq needs a list, found a single value"),
    ("robots:\n  - pose: [1, !!int q]\n", "robots[0].pose[1]: cannot read 'q'"),
])
def test_tags(text, message):
    err = _error(text)
    assert message in str(err) and err.line == text.count("\n")


def test_plain_yaml_values_unchanged():
    d = loads("a: 1.5\nb: 1_0.5\nc: .inf\ne: 010\nf: 0x1f\ng: 1:30\nh: -0.0\ni: +3\nj: 1.0e+3\nk: 1e-3\n"
              "l: !!int '7'\nm: !!float 2\nn: ~\no: yes\np: 2024-01-01\nq: '='\n", file="x.yaml")
    assert d == {"a": 1.5, "b": 10.5, "c": float("inf"), "e": 8, "f": 31, "g": 90, "h": -0.0, "i": 3, "j": 1000.0,
                 "k": "1e-3", "l": 7, "m": 2.0, "n": None, "o": True, "p": "2024-01-01", "q": "="}


def test_long_integers():
    assert loads("n: " + "9" * 401, file="x.yaml")["n"] == int("9" * 401)   # the schema bounds it
    assert "an integer of 5000 digits is too long" in str(_error("n: " + "9" * 5000 + "\n"))


# ------------------------------------------------------------------------- aliases and merge keys

def _laughs(levels: int, fan: int = 10) -> str:
    lines = ["l0: &l0 [" + ", ".join(["lol"] * fan) + "]"]
    lines += [f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * fan) + "]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


def test_billion_laughs_is_an_error():
    start = time.perf_counter()
    err = _error(_laughs(9))
    assert "billion laughs" in str(err) and err.line <= 9
    assert time.perf_counter() - start < 30       # generous: a hang would be minutes


def test_moderate_aliasing_is_fine():
    d = loads(_laughs(4), file="x.yaml")          # 10^4 values: well under the budget
    assert len(d["l3"]) == 10 and d["l3"][0] is d["l3"][1]


def test_recursive_alias_and_nesting():
    assert "recursive alias" in str(_error("a: &x [1, *x]\n"))
    assert "recursive alias" in str(_error("a: &x {b: *x}\n"))
    depth = yamlio.MAX_DEPTH
    assert loads("[" * depth + "]" * depth, file="x.yaml") is not None
    assert "nested deeper" in str(_error("[" * (depth + 1) + "]" * (depth + 1)))
    assert "nested deeper" in str(_error("[" * 5000 + "]" * 5000))
    # depth built up through aliases counts as the data's depth
    text = "a: &a " + "[" * 60 + "]" * 60 + "\nb: " + "[" * 60 + "*a" + "]" * 60 + "\n"
    assert "nested deeper" in str(_error(text))


def test_billion_laughs_in_controller_params_fails_the_experiment_quickly(tmp_path):
    (tmp_path / "s.yaml").write_text(SCENARIO)
    body = _laughs(9).replace("\n", "\n  ").rstrip()
    exp = tmp_path / "exp.yaml"
    exp.write_text(f"scenarios: [s.yaml]\nbomb:\n  {body}\ncontrollers:\n"
                   "  c: {class: 'controllers.basic_motion:Constant', params: {v: *l8}}\n")
    with pytest.raises(ConfigError, match="billion laughs") as info:
        load_experiment(exp)
    assert info.value.file == str(exp)
    proc = subprocess.run([sys.executable, "-m", "arena.cli", "batch", str(exp), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "billion laughs" in proc.stderr
    assert not (tmp_path / "o" / "experiment.json").exists()


def test_merge_keys():
    d = loads("base: &b {size: [4, 3], border: true}\nworld: {<<: *b, border: false}\n", file="w.yaml")
    assert d["world"] == {"size": [4, 3], "border": False}
    assert d["world"].line_of("border") == 2 and d["world"].line_of("size") == 1
    d = loads("a: &a {x: 1, y: 1}\nb: &b {y: 2, z: 2}\nc: {<<: [*a, *b], w: 3}\n", file="w.yaml")
    assert d["c"] == {"x": 1, "y": 1, "z": 2, "w": 3}          # the first mapping listed wins
    d = loads("a: &a {x: 1}\nb: &b {<<: *a, y: 2}\nc: {<<: *b, x: 5}\nd: *b\n", file="w.yaml")
    assert d["c"] == {"x": 5, "y": 2} and d["d"] == {"x": 1, "y": 2}
    assert "duplicate key 'border'" in str(_error("w: {<<: {a: 1}, border: 1, border: 2}\n"))
    assert "merge key" in str(_error("w: {<<: 5}\n"))


def test_merge_key_in_a_scenario(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("_base: &w {size: [4, 3], border: true}\n" + SCENARIO.replace(
        "world: {size: [4, 3]}", "world: {<<: *w, border: false}"))
    with pytest.raises(ConfigError, match="unknown key '_base'"):   # the anchor's own key is still a key
        load_scenario(path)
    path.write_text(SCENARIO.replace("world: {size: [4, 3]}", "world: {<<: {size: [4, 3], border: true}, "
                                                              "border: false}"))
    assert load_scenario(path).world.border is False


def test_duplicate_keys_and_unhashable_keys():
    assert _error("dt: 1\ndt: 2\n").line == 2
    assert "plain scalars" in str(_error("? [a]\n: 1\n"))


# -------------------------------------------------------------------------------------- files

def test_special_files_are_refused_before_reading(tmp_path):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    for path, kind in [(tmp_path, "a directory"), (fifo, "a named pipe"), (Path("/dev/zero"), "a character device")]:
        if not path.exists():
            continue
        with pytest.raises(ConfigError, match=kind) as info:
            load_file(path)
        assert info.value.file == str(path)
    with pytest.raises(ConfigError, match="a named pipe") as info:
        load_file(fifo, named_by=("s.yaml", "world", 3))
    assert (info.value.file, info.value.key, info.value.line) == ("s.yaml", "world", 3)


@pytest.mark.parametrize("world", ["/dev/zero", "/dev/stdin", "/tmp", "pipe.yaml", "."])
def test_scenario_including_special_files(tmp_path, world):
    os.mkfifo(tmp_path / "pipe.yaml")
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.replace("world: {size: [4, 3]}", f"world: {world}"))
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    err = info.value
    assert (err.file, err.key, err.line) == (str(path), "world", 1)
    assert "not a regular file" in str(err) or "not a YAML file" in str(err)


def test_size_cap(tmp_path):
    path = tmp_path / "big.yaml"
    path.write_text("a: " + "x" * 200 + "\n")
    with pytest.raises(ConfigError, match="larger than"):
        read_yaml_text(path, max_bytes=100)
    assert read_yaml_text(path, max_bytes=1000).startswith("a: x")


def test_non_utf8_bytes(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_bytes(b"a: 1\nb: caf\xe9\n")
    with pytest.raises(ConfigError, match="not UTF-8 text: byte 0xe9") as info:
        load_file(path)
    assert info.value.file == str(path) and info.value.line == 2
    (tmp_path / "s.yaml").write_text(SCENARIO.replace("world: {size: [4, 3]}", "world: bad.yaml"))
    with pytest.raises(ConfigError, match="not UTF-8") as info:
        load_scenario(tmp_path / "s.yaml")
    assert info.value.file == str(path)


def test_null_byte_in_a_path(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.replace("world: {size: [4, 3]}", 'world: "w\\0.yaml"'))
    with pytest.raises(ConfigError, match="null byte") as info:
        load_scenario(path)
    assert (info.value.file, info.value.key) == (str(path), "world")
    with pytest.raises(ConfigError, match="null byte"):
        load_file("a\0b.yaml")
    path.write_text(SCENARIO.replace("world: {size: [4, 3]}", 'world: {size: [4, 3], map: "m\\0.yaml"}'))
    with pytest.raises(ConfigError, match="null byte"):
        load_scenario(path)


def test_included_files_must_be_yaml_and_are_never_quoted(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("root:x:0:0:root:/root:/bin/bash\n")
    for key in ("world: secret.txt", "world: {size: [4, 3], map: secret.txt}"):
        path = tmp_path / "s.yaml"
        path.write_text(SCENARIO.replace("world: {size: [4, 3]}", key))
        with pytest.raises(ConfigError) as info:
            arena.load(path)
        assert "root:x" not in str(info.value) and "not a YAML file" in str(info.value)
        assert info.value.file == str(path)


def test_missing_top_level_file_names_itself(tmp_path):
    with pytest.raises(ConfigError) as info:
        load_scenario(tmp_path / "gone.yaml")
    assert str(info.value) == f"{tmp_path / 'gone.yaml'}: file not found"


def test_include_cycles_name_the_chain(tmp_path):
    (tmp_path / "a.yaml").write_text("world: b.yaml\n")
    (tmp_path / "b.yaml").write_text("world: a.yaml\n")
    with pytest.raises(ConfigError, match="include cycle") as info:
        load_scenario(tmp_path / "a.yaml")
    assert f"{tmp_path / 'a.yaml'} -> {tmp_path / 'b.yaml'} -> {tmp_path / 'a.yaml'}" in str(info.value)
    assert info.value.file == str(tmp_path / "b.yaml") and info.value.line == 1
    (tmp_path / "self.yaml").write_text("world: self.yaml\n")
    with pytest.raises(ConfigError, match="include cycle"):
        load_scenario(tmp_path / "self.yaml")


def test_no_internal_class_names(tmp_path):
    for text in ("- 1\n- 2\n", "just text\n"):
        with pytest.raises(ConfigError) as info:
            load_scenario_text(text, file="s.yaml")
        assert "YList" not in str(info.value) and "YDict" not in str(info.value)
        assert "must hold a mapping" in str(info.value)

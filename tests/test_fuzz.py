"""The fuzz suite, briefly (``make fuzz`` runs it long): mutated shipped scenarios end in a
ConfigError that names the file and line, or in a run with finite poses.

Every mutation kind runs here (:data:`PASSING` is all of :data:`KINDS`): the holes ``make
fuzz`` found are closed (docs/reliability.md); a kind that finds a failure again fails CI.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

import arena
from arena.errors import ConfigError
from fuzz.mutate import GOOD, KINDS, NUMBERS, SOURCES, make_case, run_case

HERE = Path(__file__).resolve().parent

#: The kinds CI runs: every one (``make fuzz`` over 10,000 cases finds no failure of its own).
PASSING = KINDS
#: Kinds left out of CI (none).
FAILING = tuple(k for k in KINDS if k not in PASSING)

SEED = 20261215


@pytest.fixture(scope="module")
def shared(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz-shared")


def test_every_kind_is_passing_or_failing_and_sources_are_the_shipped_scenarios():
    assert set(PASSING) <= set(KINDS) and set(PASSING) | set(FAILING) == set(KINDS)
    assert len(SOURCES) >= 40 and all(s.startswith("worlds/") for s in SOURCES)
    assert {f"number_{n}" for n in NUMBERS} <= set(KINDS)


# derandomized: CI sees the same 200 cases every time (make fuzz explores beyond them)
@settings(max_examples=200, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(index=st.integers(0, 10 ** 9), kind=st.sampled_from(PASSING))
def test_mutated_scenarios_end_in_a_located_error_or_a_finite_run(tmp_path_factory, shared, index, kind):
    case = make_case(SEED, index, (kind,))
    dest = tmp_path_factory.mktemp("case")
    result = run_case(case.write(dest, shared), case, seconds=0.5)
    assert result["outcome"] in GOOD, (case.source, case.detail, result)


def test_cases_are_reproducible(tmp_path, shared):
    for index in range(30):
        a, b = make_case(SEED, index), make_case(SEED, index)
        assert (a.source, a.kind, a.detail, a.files) == (b.source, b.kind, b.detail, b.files)
    kinds = {make_case(SEED, i).kind for i in range(400)}
    assert kinds == set(KINDS)


@pytest.mark.parametrize("kind", ["yaml_tag", "billion_laughs", "non_utf8", "include_special", "number_bigint"])
def test_each_yaml_level_kind_gives_a_config_error(tmp_path, shared, kind):
    for index in range(5):
        case = make_case(SEED, index, (kind,))
        dest = tmp_path / str(index)
        with pytest.raises(ConfigError) as info:
            arena.load(case.write(dest, shared))
        assert info.value.file is not None and info.value.line is not None, case.detail


def test_the_judge_tells_failures_apart(tmp_path, shared, monkeypatch):
    """The test above can fail: a traceback, an unlocated error, a leak and a NaN pose are caught."""
    case = make_case(SEED, 0, ("number_zero",))
    path = case.write(tmp_path, shared)

    def raising(*args, **kwargs):
        raise ValueError("boom")
    monkeypatch.setattr(arena, "load", raising)
    assert run_case(path, case)["outcome"] == "traceback"

    def unlocated(*args, **kwargs):
        raise ConfigError("bad", file="x.yaml")
    monkeypatch.setattr(arena, "load", unlocated)
    assert run_case(path, case)["outcome"] == "config_error_unlocated"

    def leaky(*args, **kwargs):
        raise ConfigError("found YList", file="x.yaml", line=3)
    monkeypatch.setattr(arena, "load", leaky)
    assert run_case(path, case)["outcome"] == "config_error_bad_text"
    monkeypatch.undo()

    real = arena.load(HERE.parent / "worlds" / "demo.yaml")

    class NaNSim:
        max_time = 0.2

        def run(self):
            result = real.run()
            for robot in result.robots.values():
                robot.final_pose = (math.nan, 0.0, 0.0)
            return result
    monkeypatch.setattr(arena, "load", lambda *a, **k: NaNSim())
    assert run_case(path, case)["outcome"] == "nonfinite"


def test_make_fuzz_script_runs_cases_in_children_and_reports(tmp_path):
    proc = subprocess.run([sys.executable, str(HERE / "fuzz" / "fuzz_scenarios.py"), "--cases", "6", "--jobs", "2",
                           "--kinds", "yaml_tag,number_nan", "--out", str(tmp_path), "--timeout", "60"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "6 cases" in proc.stdout and "config_error" in proc.stdout and "failures: 0" in proc.stdout
    assert len((tmp_path / "results.jsonl").read_text().splitlines()) == 6
    assert (tmp_path / "report.txt").exists()

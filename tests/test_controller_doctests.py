"""The shipped controllers' doctests, run on the modules as installed (``arena.controllers.*``).

pytest's own doctest collection of ``controllers/`` would import the folder a second time as
a top-level package ``controllers`` beside ``arena.controllers``: two copies of every module,
and numba's on-disk cache written under one name fails to load under the other.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil
from pathlib import Path

import pytest

import arena.controllers as package

WITH_EXAMPLES = sorted(
    info.name for info in pkgutil.iter_modules(package.__path__, package.__name__ + ".")
    if ">>> " in (Path(package.__path__[0]) / (info.name.rsplit(".", 1)[1] + ".py")).read_text()
)


def test_the_controllers_have_examples() -> None:
    assert len(WITH_EXAMPLES) >= 10


@pytest.mark.parametrize("name", WITH_EXAMPLES)
def test_doctests_of(name: str) -> None:
    result = doctest.testmod(importlib.import_module(name), report=True)
    assert result.attempted > 0 and result.failed == 0

"""The data shipped with arena, and the short names that refer to it.

arena ships scenarios (``worlds``), robot models (``robots``) and bitmap maps (``maps``). In
the repository they sit at the top (``worlds/``, ``robots/``, ``assets/maps/``); an installed
wheel holds the same folders inside the package (``arena/worlds`` ...), so the relative paths
between shipped files are the same in both.

A file names another (``world:``, ``model:``, ``map:``, an experiment's ``scenarios:``) by a
path or by a short name; :func:`resolve` finds it, trying in order:

1. the path as written, relative to the naming file's directory (the current directory for
   the command line and for YAML text), then the same with ``.yaml`` appended;
2. the shipped folder of that kind: ``model: nav_lidar`` is ``robots/nav_lidar.yaml``,
   ``world: nav/open_01`` is ``worlds/nav/open_01.yaml``, ``map: maze`` is
   ``assets/maps/maze.yaml``; a path written as in the repository (``worlds/demo.yaml``)
   is found there too. Names with ``..`` and absolute paths are never looked up there.

A name found nowhere is a :class:`~arena.errors.ConfigError` listing every place it looked.

>>> resolve("nav_lidar", "robots").name
'nav_lidar.yaml'
>>> resolve("nav/open_01", "worlds").relative_to(shipped_dir("worlds")).as_posix()
'nav/open_01.yaml'
>>> "nav_lidar" in shipped_names("robots")
True
"""

from __future__ import annotations

import glob as globlib
import os
from difflib import get_close_matches
from pathlib import Path

from ..errors import ConfigError

__all__ = ["KINDS", "DISTRIBUTION", "package_dir", "data_root", "shipped_dir", "shipped_names", "resolve",
           "resolve_glob", "describe_kind", "install_command"]

#: the distribution's name on the package index (the import name is ``arena``)
DISTRIBUTION = "arena-robotics"

#: the kinds of shipped data: the folder of each, relative to the data root
KINDS: dict[str, str] = {"worlds": "worlds", "robots": "robots", "maps": "assets/maps",
                         "experiments": "worlds/experiments"}

#: what one file of each kind is called in messages
_WHAT = {"worlds": "scenario", "robots": "robot model", "maps": "map", "experiments": "experiment"}

_SUFFIXES = (".yaml", ".yml")


def package_dir() -> Path:
    """The ``arena`` package's directory."""
    return Path(__file__).resolve().parent.parent


def data_root() -> Path:
    """Where the shipped folders are: inside the package (an installed wheel), or the
    repository's top when arena runs from a checkout (an editable install)."""
    inside = package_dir()
    if (inside / "worlds").is_dir():
        return inside
    return inside.parent


def shipped_dir(kind: str) -> Path:
    """The shipped folder of ``kind`` (one of :data:`KINDS`)."""
    return data_root() / KINDS[kind]


def describe_kind(kind: str) -> str:
    """``"robots"`` → ``"robot model"``: one file of the kind, in words."""
    return _WHAT.get(kind, kind)


def shipped_names(kind: str) -> list[str]:
    """The short names of the shipped files of ``kind``, sorted (``nav/open_01`` ...)."""
    root = shipped_dir(kind)
    if not root.is_dir():
        return []
    names = []
    for path in root.rglob("*"):
        if path.suffix in _SUFFIXES and path.is_file():
            rel = path.relative_to(root).with_suffix("").as_posix()
            if kind == "worlds" and rel.startswith("experiments/"):
                continue   # experiments are a kind of their own, not scenarios
            names.append(rel)
    return sorted(names)


def _candidates(name: str, base: Path) -> list[Path]:
    path = base / name
    out = [path]
    if Path(name).suffix.lower() not in _SUFFIXES:
        out.append(base / (name + ".yaml"))
    return out


def _shippable(name: str) -> bool:
    """Whether ``name`` may be looked up among the shipped files: relative, without ``..``."""
    path = Path(name)
    return not path.is_absolute() and ".." not in path.parts and not name.startswith("~")


def resolve(name: str | os.PathLike, kind: str, base_dir: str | os.PathLike | None = None, *,
            file: str | None = None, key: str | None = None, line: int | None = None) -> Path:
    """The file that ``name`` (a path or a short name of ``kind``) refers to.

    ``base_dir`` is the directory of the file naming it (default: the current directory);
    ``file``, ``key`` and ``line`` say where it was named, for the error when it is found
    nowhere. An existing path that is not a regular file is returned as it is (the reader
    says what is wrong with it).
    """
    text = os.fspath(name)
    if "\0" in text or not text:      # the reader reports these in its own words
        return Path(text)
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    path = Path(text).expanduser()
    tried = [path] if path.is_absolute() else _candidates(text, base)
    if _shippable(text) and kind in KINDS:
        tried += _candidates(text, shipped_dir(kind))
        if Path(text).parts[:len(Path(KINDS[kind]).parts)] == Path(KINDS[kind]).parts:
            tried += _candidates(text, data_root())    # `worlds/demo.yaml` as in the repository
    existing = [p for p in tried if os.path.lexists(p)]
    for p in existing:
        if p.is_file():
            return p
    if existing:
        return existing[0]
    if len(tried) == 1 and file is None and key is None:   # a file named on its own: say so, simply
        raise ConfigError("file not found", file=str(tried[0]))
    raise ConfigError(_not_found(text, kind, tried), file=file, key=key, line=line)


def resolve_glob(pattern: str, kind: str, base_dir: str | os.PathLike | None = None, *,
                 file: str | None = None, key: str | None = None, line: int | None = None) -> list[Path]:
    """The files a glob pattern (``nav/open_*``, ``**/*.yaml``) matches, sorted: relative to
    ``base_dir`` first, else among the shipped files of ``kind`` (``.yaml`` may be left off)."""
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    bases = [base]
    if _shippable(pattern) and kind in KINDS:
        bases.append(shipped_dir(kind))
    tried = []
    for where in bases:
        full = pattern if os.path.isabs(pattern) else str(where / pattern)
        for candidate in dict.fromkeys([full] if full.endswith(_SUFFIXES) or where == base else [full, full + ".yaml"]):
            tried.append(candidate)
            found = sorted(Path(p) for p in globlib.glob(candidate, recursive=True) if Path(p).is_file())
            if found:
                return found
    raise ConfigError(f"no {describe_kind(kind)} file matches {pattern!r}; looked for " + ", ".join(tried),
                      file=file, key=key, line=line)


def _not_found(text: str, kind: str, tried: list[Path]) -> str:
    message = f"{describe_kind(kind)} file not found: {tried[0]}"
    if len(tried) > 1:
        message += "; also looked for " + ", ".join(str(p) for p in tried[1:])
    if kind in KINDS:
        names = shipped_names(kind)
        stem = Path(text).with_suffix("").as_posix() if Path(text).suffix in _SUFFIXES else text
        hint = get_close_matches(stem, names, n=1)
        message += f" (did you mean {hint[0]!r}? " if hint else " ("
        message += f"`arena list {kind}` shows the shipped ones)"
    return message


def install_command(extra: str) -> str:
    """How to install an optional extra for the way arena was installed: from a checkout
    (an editable install, or the source on the path) ``pip install -e '.[view]'``, from a
    wheel ``pip install 'arena-robotics[view]'``."""
    root = data_root()
    if root == package_dir():       # the data inside the package: an installed wheel
        return f"pip install '{DISTRIBUTION}[{extra}]'"
    where = "." if Path.cwd().resolve() == root else str(root)
    return f"pip install -e '{where}[{extra}]'"

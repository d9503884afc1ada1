"""A seeded mutator of the shipped scenario files, and the judge of what arena makes of them.

:func:`make_case` turns ``(seed, index)`` into one mutated scenario, always the same one:
a shipped scenario file (or one of the files it includes) with one mutation of one
:data:`KINDS` kind, written into a directory of its own. :func:`run_case` loads it with
:func:`arena.load` and, when it loads, runs a few simulated seconds; :func:`outcome` says
whether that went as it must: a :class:`~arena.errors.ConfigError` that names the file and
line, or a run that ends with finite poses. Used by ``tests/test_fuzz.py`` (briefly, in
CI) and by ``tests/fuzz/fuzz_scenarios.py`` (``make fuzz``: thousands of cases, each in a
child process under a time limit).

>>> case = make_case(seed=1, index=7, kinds=("number_nan",))
>>> case.kind, case.source.startswith("worlds/")
('number_nan', True)
"""

from __future__ import annotations

import copy
import functools
import json
import math
import os
import random
import re
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[2]

_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)

#: Every shipped scenario file (a YAML file under worlds/ with robots), relative to the repository.
SOURCES: tuple[str, ...] = tuple(
    str(p.relative_to(REPO)) for p in sorted((REPO / "worlds").rglob("*.yaml"))
    if isinstance(doc := yaml.load(p.read_text(), Loader=_LOADER), dict) and "robots" in doc)

#: Keys whose string values name another file, relative to the file they are in.
_REFERENCES = {"world", "model", "map", "image"}

_BIG_INT = 10 ** 400 + 7                       # 401 digits
NUMBERS: dict[str, Any] = {
    "nan": math.nan, "inf": math.inf, "neg_inf": -math.inf, "zero": 0, "minus_one": -1,
    "huge": 1e308, "neg_huge": -1e308, "bigint": _BIG_INT, "denormal": 5e-324, "tiny": 1e-300,
    "large": 1e30, "small": 1e-9,
}

#: Mutation kinds: what each does is in :data:`_MUTATORS` (and the functions it names).
KINDS: tuple[str, ...] = (
    "delete_key", "misspell_key", "retype",
    *(f"number_{n}" for n in NUMBERS),
    "float_as_string", "huge_list", "empty_list", "degenerate_polygon",
    "include_self", "include_cycle", "include_dir", "include_special", "include_not_yaml",
    "png_truncated", "png_not_image", "png_bomb",
    "yaml_tag", "billion_laughs", "non_utf8",
)

TAGS = ("!!int x", "!!float x", "!!bool maybe", "!!timestamp notadate", "!!binary '@@'", "!!set {a, b}",
        "!foo bar", "!!python/object:os.system x", "!!str [1, 2]", "!!map [1]", "!!null x", "!!int 1.5")

_MARK = "__FUZZ_MARK__"
RUN_SECONDS = 2.0       # simulated seconds a loaded case runs


@dataclass
class Case:
    """One mutated scenario: where it came from, what was done, and the files to write."""

    seed: int
    index: int
    source: str
    kind: str
    detail: str = ""
    files: dict[str, bytes] = field(default_factory=dict, repr=False)   # name -> content
    scenario: str = "scenario.yaml"
    fifo: bool = False        # make a FIFO named fifo.yaml next to the scenario
    bomb: bool = False        # needs the shared decompression-bomb PNG
    leak_probe: str | None = None   # text that must not appear in an error message

    def write(self, dest: Path, shared: Path) -> Path:
        """Write the case's files into ``dest`` (``shared`` holds the bomb PNG); return the scenario."""
        dest, shared = dest.resolve(), shared.resolve()     # the files name each other by absolute paths
        dest.mkdir(parents=True, exist_ok=True)
        for name, data in self.files.items():
            text = data.replace(b"@DEST@", str(dest).encode()).replace(b"@SHARED@", str(shared).encode())
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            (dest / name).write_bytes(text)
        if self.fifo:
            os.mkfifo(dest / "fifo.yaml")
        if self.bomb:
            bomb_png(shared)
        return dest / self.scenario


# ------------------------------------------------------------------------------------ helpers

def _absolutize(doc: Any, base: Path) -> Any:
    """Make the file references of a loaded YAML document absolute (so it can be moved)."""
    if isinstance(doc, dict):
        out = {}
        for k, v in doc.items():
            if k in _REFERENCES and isinstance(v, str):
                out[k] = str((base / v).resolve())
            elif k == "class" and isinstance(v, str) and ".py:" in v and not v.startswith("/"):
                out[k] = str((base / v).resolve())
            else:
                out[k] = _absolutize(v, base)
        return out
    if isinstance(doc, list):
        return [_absolutize(v, base) for v in doc]
    return doc


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path into a nested document (the root excluded)."""
    out = []
    if isinstance(node, dict):
        for k, v in node.items():
            out.append(prefix + (k,))
            out += _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.append(prefix + (i,))
            out += _paths(v, prefix + (i,))
    return out


def _get(doc: Any, path: tuple) -> Any:
    for k in path:
        doc = doc[k]
    return doc


def _set(doc: Any, path: tuple, value: Any) -> None:
    _get(doc, path[:-1])[path[-1]] = value


def _text(path: tuple) -> str:
    out = ""
    for k in path:
        out += f"[{k}]" if isinstance(k, int) else (f".{k}" if out else str(k))
    return out


def _dump(doc: Any) -> str:
    # leaf lists and mappings in flow style, as the shipped files write them; a 401-digit
    # integer is written as its digits (YAML reads it back as an integer)
    return yaml.dump(doc, Dumper=_DUMPER, sort_keys=False, width=1000, allow_unicode=True,
                     default_flow_style=None)


@functools.lru_cache(maxsize=None)
def _source(path: Path) -> Any:
    """A shipped YAML file, loaded once, its references made absolute (callers copy it)."""
    return _absolutize(yaml.load(path.read_text(), Loader=_LOADER), path.parent)


def bomb_png(shared: Path) -> Path:
    """A small PNG file of 20000 x 10000 pixels (200 Mpx), made once per shared directory."""
    path = shared / "bomb.png"
    if not path.exists():
        from PIL import Image
        shared.mkdir(parents=True, exist_ok=True)
        tmp = shared / "bomb.tmp.png"
        Image.new("1", (20000, 10000), 1).save(tmp, optimize=False)
        tmp.replace(path)
    return path


# ------------------------------------------------------------------------------- the mutators

def _numbers(doc: Any) -> list[tuple]:
    return [p for p in _paths(doc) if isinstance(_get(doc, p), (int, float)) and not isinstance(_get(doc, p), bool)]


def _number(name: str) -> Callable[[random.Random, dict, Case], None]:
    def mutate(rng: random.Random, doc: dict, case: Case) -> None:
        targets = _numbers(doc)
        path = rng.choice(targets)
        _set(doc, path, NUMBERS[name])
        case.detail = f"{_text(path)} = {name}"
    return mutate


def _delete_key(rng: random.Random, doc: dict, case: Case) -> None:
    path = rng.choice(_paths(doc))
    parent = _get(doc, path[:-1])
    del parent[path[-1]]
    case.detail = f"delete {_text(path)}"


def _typo(rng: random.Random, word: str) -> str:
    if len(word) < 2:
        return word + "x"
    i = rng.randrange(len(word))
    how = rng.choice(("drop", "swap", "add", "case"))
    if how == "drop":
        return word[:i] + word[i + 1:]
    if how == "swap" and i < len(word) - 1:
        return word[:i] + word[i + 1] + word[i] + word[i + 2:]
    if how == "case":
        return word.upper()
    return word[:i] + rng.choice("aeiouxz_") + word[i:]


def _misspell_key(rng: random.Random, doc: dict, case: Case) -> None:
    keys = [p for p in _paths(doc) if isinstance(p[-1], str)]
    path = rng.choice(keys)
    parent = _get(doc, path[:-1])
    new = _typo(rng, path[-1])
    items = [(new if k == path[-1] else k, v) for k, v in parent.items()]
    parent.clear()
    parent.update(items)
    case.detail = f"rename {_text(path)} -> {new!r}"


def _retype(rng: random.Random, doc: dict, case: Case) -> None:
    path = rng.choice(_paths(doc))
    value = rng.choice(["text", "", [1, 2], [], {"a": 1}, {}, True, None, 3, -2.5, [[0, 0], [1, 1]]])
    _set(doc, path, value)
    case.detail = f"{_text(path)} = {json.dumps(value)}"


def _float_as_string(rng: random.Random, doc: dict, case: Case) -> None:
    path = rng.choice(_numbers(doc))
    value = rng.choice(["1e-3", "2E5", "5e-324", "1e308", "-3e7", "1.5e3", "0.5e-2"])
    _set(doc, path, _MARK)
    case.detail = f"{_text(path)} = {value} (plain)"
    case.files["__text_patch__"] = json.dumps({_MARK: value}).encode()


def _huge_list(rng: random.Random, doc: dict, case: Case) -> None:
    lists = [p for p in _paths(doc) if isinstance(_get(doc, p), list) and _get(doc, p)]
    path = rng.choice(lists)
    items = _get(doc, path)
    n = rng.choice([5_000, 10_000, 20_000])
    _set(doc, path, [copy.deepcopy(rng.choice(items)) for _ in range(n)])
    case.detail = f"{_text(path)} x {n}"


def _empty_list(rng: random.Random, doc: dict, case: Case) -> None:
    lists = [p for p in _paths(doc) if isinstance(_get(doc, p), list)]
    path = rng.choice(lists)
    _set(doc, path, [])
    case.detail = f"{_text(path)} = []"


_POLYGONS = {
    "point": [[1, 1], [1, 1], [1, 1]], "collinear": [[0.5, 0.5], [1, 1], [1.5, 1.5]],
    "bowtie": [[0.5, 0.5], [1.5, 1.5], [1.5, 0.5], [0.5, 1.5]], "two_points": [[0.5, 0.5], [1.5, 1.5]],
    "nano": [[0.5, 0.5], [0.5 + 1e-9, 0.5], [0.5, 0.5 + 1e-9]], "far": [[0, 0], [1e308, 0], [0, 1e308]],
    "duplicates": [[0.5, 0.5], [0.5, 0.5], [1.5, 0.5], [1.5, 1.5]], "nan": [[0, 0], [math.nan, 1], [1, 0]],
}


def _degenerate_polygon(rng: random.Random, doc: dict, case: Case) -> None:
    name = rng.choice(sorted(_POLYGONS))
    points = _POLYGONS[name]
    polys = [p for p in _paths(doc) if p[-1] == "points" and isinstance(_get(doc, p), list)]
    world = doc.get("world")
    if polys and rng.random() < 0.6:
        path = rng.choice(polys)
        _set(doc, path, points)
        case.detail = f"{_text(path)} = {name} polygon"
    elif "shape" in doc:                      # a robot model file
        doc["shape"] = {"type": "polygon", "points": points}
        case.detail = f"shape = {name} polygon"
    elif isinstance(world, dict) or "size" in doc:   # a scenario with an inline world, or a world file
        (world if isinstance(world, dict) else doc).setdefault("obstacles", []).append(
            {"type": "polygon", "points": points})
        case.detail = f"obstacles += {name} polygon"
    elif "robots" in doc:
        robot = rng.choice(doc["robots"])
        robot["model"] = {"shape": {"type": "polygon", "points": points},
                          "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1}}
        case.detail = f"robot model = {name} polygon"
    else:
        raise ValueError("no polygon to make here")


def _reference_paths(doc: dict) -> list[tuple]:
    return [p for p in _paths(doc) if p[-1] in _REFERENCES]


def _include(rng: random.Random, doc: dict, case: Case, target: str, what: str) -> None:
    """Point a file reference (or the world) at ``target``."""
    refs = _reference_paths(doc)
    if refs and rng.random() < 0.7:
        path = rng.choice(refs)
    else:
        path = ("world",)
    if path == ("world",) and isinstance(doc.get("world"), dict) and rng.random() < 0.5:
        path = ("world", "map")
    _set(doc, path, target)
    case.detail = f"{_text(path)} = {what}"


def _include_self(rng: random.Random, doc: dict, case: Case) -> None:
    _include(rng, doc, case, "@DEST@/scenario.yaml", "the file itself")


def _include_cycle(rng: random.Random, doc: dict, case: Case) -> None:
    doc["world"] = "@DEST@/other.yaml"
    case.files["other.yaml"] = b"world: @DEST@/scenario.yaml\n"
    case.detail = "world = other.yaml, whose world is this file"


def _include_dir(rng: random.Random, doc: dict, case: Case) -> None:
    target = rng.choice(["@DEST@", "/tmp", "@DEST@/sub.yaml"])
    case.files["sub.yaml/.keep"] = b""
    _include(rng, doc, case, target, f"a directory ({target.replace('@DEST@', 'case dir')})")


def _include_special(rng: random.Random, doc: dict, case: Case) -> None:
    target = rng.choice(["/dev/zero", "/dev/stdin", "/dev/null", "/dev/urandom", "@DEST@/fifo.yaml"])
    case.fifo = target.endswith("fifo.yaml")
    _include(rng, doc, case, target, target.replace("@DEST@/", ""))


def _include_not_yaml(rng: random.Random, doc: dict, case: Case) -> None:
    secret = "root:x:0:0:fuzzsecret:/root:/bin/bash"
    name = rng.choice(["passwd", "notes.txt", "data.yaml"])
    case.files[name] = (secret + "\ndaemon:x:1:1::/:/bin/false\n").encode()
    if not name.endswith(".yaml"):     # a file named .yaml is a YAML file: its errors may quote it
        case.leak_probe = "fuzzsecret"
    _include(rng, doc, case, f"@DEST@/{name}", f"a non-YAML file named {name}")


def _map_with(doc: dict, case: Case, image: str) -> str:
    world = doc.get("world")
    if not isinstance(world, dict):
        doc["world"] = world = {"size": [8, 6]}
    world["map"] = {"image": image, "resolution": 0.05}
    return "world.map.image"


def _png_truncated(rng: random.Random, doc: dict, case: Case) -> None:
    data = (REPO / "assets/maps/room.png").read_bytes()
    cut = rng.randrange(1, len(data) - 1)
    case.files["map.png"] = data[:cut]
    case.detail = f"{_map_with(doc, case, '@DEST@/map.png')} = room.png cut at {cut} of {len(data)} bytes"


def _png_not_image(rng: random.Random, doc: dict, case: Case) -> None:
    data = rng.choice([b"not an image\n", bytes(rng.randrange(256) for _ in range(200)), b"",
                       b"\x89PNG\r\n\x1a\n" + b"\0" * 40])
    case.files["map.png"] = data
    case.detail = f"{_map_with(doc, case, '@DEST@/map.png')} = {len(data)} bytes that are not a PNG"


def _png_bomb(rng: random.Random, doc: dict, case: Case) -> None:
    case.bomb = True
    case.detail = f"{_map_with(doc, case, '@SHARED@/bomb.png')} = a 200 Mpx PNG"


def _yaml_tag(rng: random.Random, doc: dict, case: Case) -> None:
    path = rng.choice(_paths(doc))
    tag = rng.choice(TAGS)
    _set(doc, path, _MARK)
    case.files["__text_patch__"] = json.dumps({_MARK: tag}).encode()
    case.detail = f"{_text(path)} = {tag}"


def _laughs(levels: int = 9) -> str:
    parts = ["&l0 [" + ", ".join(["lol"] * 10) + "]"]
    parts += [f"&l{i} [" + ", ".join([f"*l{i - 1}"] * 10) + "]" for i in range(1, levels)]
    return "[" + ", ".join(parts) + "]"


def _billion_laughs(rng: random.Random, doc: dict, case: Case) -> None:
    controllers = [p for p in _paths(doc) if p[-1] == "controller"]
    if controllers and rng.random() < 0.5:
        path = rng.choice(controllers)
        ctl = _get(doc, path)
        _set(doc, path, {"class": ctl if isinstance(ctl, str) else ctl.get("class"), "params": {"x": _MARK}})
        path = path + ("params", "x")
    else:
        path = rng.choice(_paths(doc))
        _set(doc, path, _MARK)
    case.files["__text_patch__"] = json.dumps({_MARK: _laughs()}).encode()
    case.detail = f"{_text(path)} = a billion laughs"


_BAD_BYTES = (b"\xff", b"\xfe\xff", b"\xc3\x28", b"\xed\xa0\x80", b"\x80", b"\xf8\x88\x80\x80\x80", b"\xe9")


def _non_utf8(rng: random.Random, doc: dict, case: Case) -> None:
    case.files["__bytes_patch__"] = rng.choice(_BAD_BYTES)
    case.detail = "invalid UTF-8 bytes inserted"


_MUTATORS: dict[str, Callable[[random.Random, dict, Case], None]] = {
    "delete_key": _delete_key, "misspell_key": _misspell_key, "retype": _retype,
    **{f"number_{n}": _number(n) for n in NUMBERS},
    "float_as_string": _float_as_string, "huge_list": _huge_list, "empty_list": _empty_list,
    "degenerate_polygon": _degenerate_polygon, "include_self": _include_self, "include_cycle": _include_cycle,
    "include_dir": _include_dir, "include_special": _include_special, "include_not_yaml": _include_not_yaml,
    "png_truncated": _png_truncated, "png_not_image": _png_not_image, "png_bomb": _png_bomb,
    "yaml_tag": _yaml_tag, "billion_laughs": _billion_laughs, "non_utf8": _non_utf8,
}
assert set(_MUTATORS) == set(KINDS)


def _included_files(doc: dict) -> list[tuple[tuple, Path]]:
    """(key path in the scenario, absolute path) of the YAML files it names."""
    return [(p, Path(_get(doc, p))) for p in _reference_paths(doc)
            if p[-1] in ("world", "model", "map") and isinstance(_get(doc, p), str) and _get(doc, p).endswith(".yaml")]


def make_case(seed: int, index: int, kinds: tuple[str, ...] = KINDS, sources: tuple[str, ...] = SOURCES) -> Case:
    """The ``index``-th case of the fuzz run ``seed``: the same files every time."""
    rng = random.Random(f"arena-fuzz:{seed}:{index}")
    source = rng.choice(sources)
    kind = rng.choice(kinds)
    case = Case(seed, index, source, kind)
    path = REPO / source
    doc = copy.deepcopy(_source(path))
    target, target_name = doc, "scenario.yaml"
    included = _included_files(doc)
    # now and then the mutation goes into a file the scenario includes (world, robot, map)
    if included and kind not in ("include_cycle", "png_bomb", "png_truncated", "png_not_image") and rng.random() < 0.3:
        ref, inc_path = rng.choice(included)
        inc = copy.deepcopy(_source(inc_path))
        if isinstance(inc, dict) and _paths(inc):
            target_name = f"included_{inc_path.name}"
            _set(doc, ref, f"@DEST@/{target_name}")
            target = inc
    try:
        _MUTATORS[kind](rng, target, case)
    except (IndexError, ValueError, KeyError):   # nothing of that sort in the chosen file: the scenario
        target, target_name = doc, "scenario.yaml"
        _MUTATORS[kind](rng, target, case)
    if target_name != "scenario.yaml":
        case.detail = f"in {target_name[9:]}: {case.detail}"
    text_patch = json.loads(case.files.pop("__text_patch__", b"{}"))
    byte_patch = case.files.pop("__bytes_patch__", None)
    for name, content in ((target_name, target), ("scenario.yaml", doc)) if target is not doc else (("scenario.yaml", doc),):
        text = _dump(content)
        if name == target_name:
            for mark, value in text_patch.items():
                text = re.sub(rf"'?{mark}'?", lambda _m, v=value: v, text)
        data = text.encode("utf-8")
        if name == target_name and byte_patch is not None:
            at = rng.randrange(len(data) + 1)
            data = data[:at] + byte_patch + data[at:]
        case.files[name] = data
    return case


# ---------------------------------------------------------------------------------- the judge

#: Outcomes that are as they must be; every other outcome is a failure to fix.
GOOD = ("config_error", "run")


def _site(tb: Any) -> str:
    """The innermost frame of arena's (or the controllers') code in a traceback: 'file:line func'."""
    frames = traceback.extract_tb(tb)
    ours = [f for f in frames if "/arena/" in f.filename or "/controllers/" in f.filename] or frames
    f = ours[-1]
    rel = f.filename.split("/arena/", 1)[-1] if "/arena/" in f.filename else f.filename.split("/")[-1]
    prefix = "arena/" if "/arena/" in f.filename else ""
    return f"{prefix}{rel}:{f.lineno} {f.name}"


def _finite_poses(result: Any) -> bool:
    for robot in result.robots.values():
        if not all(math.isfinite(v) for v in robot.final_pose):
            return False
        traj = robot.trajectory
        if traj is not None and len(traj) and not bool(np.isfinite(traj[:, :4]).all()):
            return False
    return True


def run_case(path: Path, case: Case | None = None, seconds: float = RUN_SECONDS) -> dict:
    """Load ``path`` and run it for ``seconds`` simulated seconds; the outcome as a dict.

    ``outcome`` is one of: ``config_error`` (a ConfigError naming a real file and a line),
    ``config_error_unlocated`` (one without), ``config_error_bad_text`` (one whose message
    shows an internal class name, ``<input>``, or text of a non-YAML file), ``run`` (finite
    poses), ``nonfinite`` (a pose became NaN or infinite), ``traceback`` (any other
    exception). ``site`` is where it was raised (``file:line function``).
    """
    import arena
    from arena.errors import ConfigError
    try:
        try:
            sim = arena.load(str(path))
        except ConfigError as exc:
            return _judge_config_error(exc, case)
        sim.max_time = min(sim.max_time, seconds)
        result = sim.run()
    except ConfigError as exc:    # raised while running: a late check
        out = _judge_config_error(exc, case)
        out["phase"] = "run"
        return out
    except BaseException as exc:  # noqa: BLE001 - the point is to catch everything
        if isinstance(exc, KeyboardInterrupt):
            raise
        return {"outcome": "traceback", "type": type(exc).__name__, "site": _site(exc.__traceback__),
                "message": _short(exc)}
    if not _finite_poses(result):
        poses = {n: [round(v, 3) if math.isfinite(v) else str(v) for v in r.final_pose]
                 for n, r in result.robots.items()}
        return {"outcome": "nonfinite", "site": case.detail if case else "", "message": json.dumps(poses)}
    return {"outcome": "run", "statuses": sorted({r.status for r in result.robots.values()})}


def _short(exc: BaseException) -> str:
    try:
        text = str(exc)
    except BaseException:  # noqa: BLE001
        text = "<unprintable>"
    return text[:300]


def _judge_config_error(exc: Any, case: Case | None) -> dict:
    text = _short(exc)
    out = {"site": _site(exc.__traceback__), "message": text}
    bad_text = ("YList" in text or "YDict" in text or "<class" in text or "<input>" in text
                or (case is not None and case.leak_probe is not None and case.leak_probe in str(exc)))
    located = exc.file is not None and not str(exc.file).startswith("<") and exc.line is not None
    if bad_text:
        out["outcome"] = "config_error_bad_text"
    elif not located:
        out["outcome"] = "config_error_unlocated"
    else:
        out["outcome"] = "config_error"
        out["keyed"] = exc.key is not None
    return out

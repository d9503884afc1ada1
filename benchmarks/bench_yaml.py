"""YAML loading benchmark: libyaml under arena's strict line-tracking reader, against the pure parser.

A scenario with N obstacles (rects, circles and polygons in turn; default 10,000) is written
to a temporary file and read back by :func:`arena.config.yamlio.load_file` with the libyaml
parser and with the pure-Python one (the reader arena had before), best of ``--repeat``; then
the whole :func:`arena.config.load_scenario` (reading plus schema validation) with each. Both
readers give the same values and lines (``tests/test_yamlio.py``); the table prints the times
and the ratio pure / libyaml measured in this process.

Usage: ``python benchmarks/bench_yaml.py [--obstacles 10000] [--repeat 3]``
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from arena.config import scenario as scenario_mod
from arena.config import yamlio


def scenario_text(n: int) -> str:
    """A valid scenario with ``n`` obstacles in a square world, one robot in a free corner."""
    side = max(10, int((n * 4) ** 0.5) + 4)
    lines = [f"name: bench-{n}", "max_time: 1", "world:", f"  size: [{side}, {side}]", "  obstacles:"]
    for i in range(n):
        x, y = 3 + (i % (side // 2 - 2)) * 2, 3 + (i // (side // 2 - 2)) * 2
        kind = i % 3
        if kind == 0:
            lines.append(f"    - {{type: rect, center: [{x}, {y}], size: [0.5, 0.4], heading_deg: {i % 90}}}")
        elif kind == 1:
            lines.append(f"    - type: circle\n      center: [{x}, {y}]\n      radius: 0.3")
        else:
            lines.append(f"    - {{type: polygon, points: [[{x - 0.3}, {y - 0.3}], [{x + 0.3}, {y - 0.3}], "
                         f"[{x}, {y + 0.3}]], name: p{i}}}")
    lines += ["robots:", "  - name: r1", "    pose: [1, 1, 0]",
              "    model: {shape: {type: circle, radius: 0.2},",
              "            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}"]
    return "\n".join(lines) + "\n"


def _best(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--obstacles", type=int, default=10_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    if not yamlio.HAVE_LIBYAML:
        raise SystemExit("PyYAML has no libyaml here: nothing to compare")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "big.yaml"
        path.write_text(scenario_text(args.obstacles))
        size = path.stat().st_size
        assert yamlio.load_file(path) == yamlio.load_file(path, pure=True)
        read_c = _best(lambda: yamlio.load_file(path), args.repeat)
        read_py = _best(lambda: yamlio.load_file(path, pure=True), args.repeat)
        original = yamlio.HAVE_LIBYAML
        try:
            full_c = _best(lambda: scenario_mod.load_scenario(path), args.repeat)
            yamlio.HAVE_LIBYAML = False
            full_py = _best(lambda: scenario_mod.load_scenario(path), args.repeat)
        finally:
            yamlio.HAVE_LIBYAML = original
    print(f"{args.obstacles:,} obstacles, {size / 1e6:.2f} MB, best of {args.repeat}")
    print("| step | pure parser [s] | libyaml [s] | pure / libyaml |")
    print("|---|---|---|---|")
    print(f"| read the YAML (load_file) | {read_py:.3f} | {read_c:.3f} | {read_py / read_c:.2f} |")
    print(f"| load_scenario (read + validate) | {full_py:.3f} | {full_c:.3f} | {full_py / full_c:.2f} |")


if __name__ == "__main__":
    main()

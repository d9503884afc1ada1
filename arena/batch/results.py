"""The results directory: results.jsonl (append + fsync per row), results.csv, runs/."""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path
from typing import Iterable

import numpy as np

from ..recording.results import _finite
from .experiment import Experiment
from .plan import Cell

__all__ = ["read_results"]


def read_results(out_dir: str | Path) -> list[dict]:
    """The rows of ``DIR/results.jsonl`` (a torn last line is ignored; the last row of an id wins)."""
    path = Path(out_dir) / "results.jsonl"
    rows: dict[str, dict] = {}
    if not path.exists():
        return []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            line = line.strip()
            if not line:
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue    # a line torn by a kill mid-write
            rows[row["id"]] = row
    return list(rows.values())


def _repair_tail(path: Path) -> None:
    """Drop a torn last line so appended rows start on a line of their own."""
    if not path.exists() or path.stat().st_size == 0:
        return
    with open(path, "rb+") as fh:
        data = fh.read()
        if data.endswith(b"\n"):
            return
        cut = data.rfind(b"\n") + 1
        fh.truncate(cut)


def _csv_columns(exp: Experiment, cells: Iterable[Cell]) -> list[str]:
    params: list[str] = []
    for cell in cells:
        for k, _ in cell.params:
            if k not in params:
                params.append(k)
    metrics = [m for m in exp.metrics if m != "status"]
    if exp.mode == "tournament":
        return (["id", "scenario", "a", "b", "seed"] + [f"param.{p}" for p in params]
                + ["a_side", "b_side", "status", "winner", "score_a", "score_b", "reason"]
                + [m for m in metrics if m != "reason"] + ["wall_time", "error"])
    return (["id", "scenario", "controller", "seed"] + [f"param.{p}" for p in params] + ["status"]
            + metrics + ["wall_time", "error"])


def _csv_line(row: dict, columns: list[str]) -> list[str]:
    out = []
    for col in columns:
        if col.startswith("param."):
            value = row.get("params", {}).get(col[6:])
        elif col in row:
            value = row[col]
        else:
            value = row.get("metrics", {}).get(col)
        if value is None:
            out.append("")
        elif isinstance(value, float):
            out.append(repr(value))
        elif isinstance(value, (list, dict)):
            out.append(json.dumps(value))
        else:
            out.append(str(value))
    return out


class _Writer:
    def __init__(self, out_dir: Path, columns: list[str], existing: list[dict]) -> None:
        self.dir = out_dir
        self.columns = columns
        (out_dir / "runs").mkdir(parents=True, exist_ok=True)
        self.jsonl_path = out_dir / "results.jsonl"
        _repair_tail(self.jsonl_path)
        self.jsonl = open(self.jsonl_path, "a", encoding="utf-8")
        self.csv_fh = open(out_dir / "results.csv", "w", newline="", encoding="utf-8")
        self.csv = csv.writer(self.csv_fh)
        self.csv.writerow(columns)
        for row in existing:
            self.csv.writerow(_csv_line(row, columns))
        self.csv_fh.flush()

    def write(self, row: dict, payload: dict, cell: Cell) -> None:
        if payload.get("result") is not None:
            doc = {"cell": _cell_doc(cell), "command": cell.command(), "result": payload["result"]}
            _atomic_write(self.dir / "runs" / f"{cell.id}.json", (json.dumps(_finite(doc)) + "\n").encode())
        if payload.get("trajectories"):
            buf = io.BytesIO()
            np.savez_compressed(buf, **{f"robot_{k}": v for k, v in payload["trajectories"].items()})
            _atomic_write(self.dir / "runs" / f"{cell.id}.npz", buf.getvalue())
            row["trajectory_file"] = f"runs/{cell.id}.npz"
        self.jsonl.write(json.dumps(_finite(row)) + "\n")
        self.jsonl.flush()
        os.fsync(self.jsonl.fileno())
        self.csv.writerow(_csv_line(row, self.columns))
        self.csv_fh.flush()

    def close(self) -> None:
        self.jsonl.close()
        self.csv_fh.close()


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        fh.write(data)
    os.replace(tmp, path)


def _cell_doc(cell: Cell) -> dict:
    doc = {"id": cell.id, "scenario": cell.scenario, "scenario_file": cell.scenario_file,
           "controller": cell.controller, "seed": cell.seed, "params": dict(cell.params),
           "overrides": cell.overrides}
    if cell.match is not None:
        doc["match"] = list(cell.match)
    return doc


def _row(cell: Cell, payload: dict) -> dict:
    row = {"id": cell.id, "scenario": cell.scenario, "scenario_file": cell.scenario_file,
           "controller": cell.controller, "seed": cell.seed, "params": dict(cell.params)}
    if cell.group is not None:
        row["group"] = cell.group
    if cell.match is not None:     # a failed match still names its players
        row["a"], row["b"] = cell.match
    row.update(payload["row"])
    row.setdefault("error", None)
    row.setdefault("metrics", {})
    return row


def _finalize(out_dir: Path, cells: list[Cell], columns: list[str]) -> list[dict]:
    """Rewrite results.jsonl (atomically) and results.csv in grid order, one row per cell."""
    rows = {r["id"]: r for r in read_results(out_dir)}
    order = [c.id for c in cells if c.id in rows] + [i for i in rows if i not in {c.id for c in cells}]
    ordered = [rows[i] for i in order]
    text = "".join(json.dumps(r) + "\n" for r in ordered)
    tmp = out_dir / "results.jsonl.tmp"
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, out_dir / "results.jsonl")
    with open(out_dir / "results.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(columns)
        for row in ordered:
            writer.writerow(_csv_line(row, columns))
    return ordered

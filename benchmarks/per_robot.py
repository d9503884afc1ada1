"""The benchmarks' constant twist called one robot at a time: ``Constant`` of
``controllers/basic_motion.py`` without its batched form (``step_many``), so that
``bench_scale.py --per-robot`` and ``bench_vs_irsim.py``'s ``P`` cases measure the
per-robot controller call beside the batched one."""

from __future__ import annotations

from arena.controllers.basic_motion import Constant as _Constant


class Constant(_Constant):
    """The same controller, one ``step`` call per robot and step."""

    step_many = None

#: this controller as a scenario names it (by file path: the benchmarks are no package)
REF = f"{__file__}:Constant"

"""Every analysis of the registry in one call, with the paper's published values beside ours."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np
import pandas as pd

from . import registry
from .factors import check_paper_design
from .means import cell_means
from .paper import paper_values, with_paper_values
from .registry import Analysis, Context
from .tidy import Design

__all__ = ["Results", "run_all", "to_jsonable"]


@dataclass
class Results:
    """All results as tidy DataFrames, keyed as in stats.json.

    Attributes
    ----------
    tables
        Analysis key → its table, with the paper's values (``paper_*``, ``agrees``).
    n_participants, n_trials
        Counts after exclusions (practice trials left out).
    cells
        The :func:`~.means.cell_means` every analysis (and figure) starts from.
    analyses
        The analyses that ran, in order (they shape stats.json and the report).
    """

    tables: dict[str, pd.DataFrame]
    n_participants: int
    n_trials: int
    cells: pd.DataFrame
    analyses: tuple[Analysis, ...]


def run_all(
    trials: pd.DataFrame,
    design: Design,
    progress: Callable[[str], None] | None = None,
    analyses: Sequence[Analysis] | None = None,
) -> Results:
    """Compute every analysis of :data:`~.registry.ANALYSES` (or ``analyses``), in order.

    Raises ValueError unless the protocol's conditions 1–6 are the paper's. Each table gets the
    paper's values in ``paper_*`` columns where the paper gives them (the analysis's
    :class:`~.paper.PaperColumns`).
    """
    say = progress or (lambda _m: None)
    check_paper_design(design)
    todo = tuple(registry.ANALYSES if analyses is None else analyses)
    keys = [a.key for a in todo]
    if len(set(keys)) != len(keys):
        raise ValueError(f"analysis keys must be unique, got {keys}")
    ctx = Context(trials=trials, design=design, cells=cell_means(trials, design), tables={})
    for a in todo:
        say(f"{a.key}: {a.description}")
        ctx.tables[a.key] = a.compute(ctx)
    pv = paper_values()
    tables = {a.key: with_paper_values(ctx.tables[a.key], a.paper, pv) if a.paper else ctx.tables[a.key] for a in todo}
    return Results(
        tables=tables,
        n_participants=int(trials["participant"].nunique()),
        n_trials=len(trials),
        cells=ctx.cells,
        analyses=todo,
    )


def to_jsonable(df: pd.DataFrame) -> list[dict[str, Any]]:
    """Rows as dicts with NaN → None (valid JSON)."""
    out = []
    for rec in df.to_dict(orient="records"):
        clean = {}
        for k, v in rec.items():
            if isinstance(v, (float, np.floating)):
                clean[k] = None if not np.isfinite(v) else float(v)
            elif isinstance(v, (np.integer,)):
                clean[k] = int(v)
            elif isinstance(v, (np.bool_,)):
                clean[k] = bool(v)
            else:
                clean[k] = v
        out.append(clean)
    return out

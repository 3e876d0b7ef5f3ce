"""The paper's published values, put beside ours.

The values live in ``resources/paper_values.json``, typed from the paper. Each analysis of the
registry (:mod:`.registry`) says where its published values are with a :class:`PaperColumns`;
:func:`with_paper_values` adds them to its table as ``paper_*`` columns, and ``agrees`` where
the paper gives a p.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources
from typing import Any

import numpy as np
import pandas as pd

__all__ = ["PaperColumns", "paper_values", "with_paper_values", "paper_significant", "agrees"]


def paper_values() -> dict[str, Any]:
    """The published values (``resources/paper_values.json``), typed from the paper."""
    with resources.files("emoface_analysis").joinpath("resources/paper_values.json").open(encoding="utf-8") as f:
        return json.load(f)


@dataclass(frozen=True)
class PaperColumns:
    """Where a result table's published values are in ``paper_values.json``.

    Attributes
    ----------
    source
        Top-level key of ``paper_values.json``.
    keys
        The table's columns that select a published entry, outermost first: the entry of a row
        is ``pv[source][row[keys[0]]][row[keys[1]]]…``. When ``pv[source]`` is a list of
        records, the entry is the record whose ``keys`` equal the row's. ``()``: one entry for
        every row.
    columns
        The entry's fields to copy, each into ``paper_<field>``; ``None``: the entry itself
        goes into one column ``paper``.
    """

    source: str
    keys: tuple[str, ...]
    columns: tuple[str, ...] | None


def _entry(src: Any, path: tuple[Any, ...]) -> Any:
    node = src
    for v in path:
        if not isinstance(node, dict):
            return None
        node = node.get(v)
    return node


def with_paper_values(df: pd.DataFrame, spec: PaperColumns, pv: dict[str, Any]) -> pd.DataFrame:
    """Add ``paper_*`` columns to one result table from the published values ``pv``.

    Missing values stay NaN (the paper does not report them). p values that the paper gives only
    as a bound ("<0.05", "ns") are kept as text in ``paper_p``. Where there is a ``paper_p``,
    ``agrees`` compares it with our ``p_gg`` (when the table has one) or ``p``
    (:func:`agrees`).
    """
    if spec.source not in pv:
        raise KeyError(f"paper_values.json has no {spec.source!r}; it has {sorted(pv)}")
    df = df.copy()
    src = pv[spec.source]
    paths = list(zip(*(df[k] for k in spec.keys))) if spec.keys else [()] * len(df)
    if isinstance(src, list):
        by_keys = {tuple(r[k] for k in spec.keys): r for r in src}
        entries = [by_keys.get(path) for path in paths]
    else:
        entries = [_entry(src, path) for path in paths]
    if spec.columns is None:
        df["paper"] = entries
    else:
        for col in spec.columns:
            df[f"paper_{col}"] = [e.get(col) if isinstance(e, dict) else None for e in entries]
    if "paper_p" in df.columns:
        ours = "p_gg" if "p_gg" in df.columns else "p"
        df["agrees"] = [agrees(o, pp) for o, pp in zip(df[ours], df["paper_p"])]
    # object columns mixing None and numbers: use NaN for missing numbers
    for c in df.columns:
        if c.startswith("paper_") and df[c].map(lambda v: v is None or isinstance(v, (int, float))).all():
            df[c] = pd.to_numeric(df[c], errors="coerce")
    return df


def paper_significant(p: Any, alpha: float = 0.05) -> bool | None:
    """Whether the paper reports a result as significant at ``alpha``.

    ``"ns"`` → False; a bound ``"<0.02"`` → True when the bound is ≤ ``alpha`` (the paper uses
    .05 throughout); a printed p → p ≤ ``alpha`` (its Table 2 marks p = .05 as significant);
    missing → None.
    """
    if p is None or (isinstance(p, float) and not np.isfinite(p)):
        return None
    if isinstance(p, str):
        t = p.strip().lower()
        if t == "ns":
            return False
        if t.startswith("<") or t.startswith("="):
            return float(t[1:]) <= alpha
        return float(t) <= alpha
    return float(p) <= alpha


def agrees(ours: Any, paper_p: Any, alpha: float = 0.05) -> bool | None:
    """True when our p and the paper's p fall on the same side of ``alpha``; None when the paper
    gives no p or ours is undefined."""
    sig = paper_significant(paper_p, alpha)
    if sig is None or ours is None or not np.isfinite(ours):
        return None
    return bool((ours < alpha) == sig)

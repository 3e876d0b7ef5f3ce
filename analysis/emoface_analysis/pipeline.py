"""Every analysis of the paper in one call, with the paper's published values beside ours."""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources
from typing import Any, Callable

import numpy as np
import pandas as pd

from . import analyses as A
from .tidy import Design

__all__ = ["Results", "run_all", "paper_values", "with_paper_values"]


def paper_values() -> dict[str, Any]:
    """The published values (``resources/paper_values.json``), typed from the paper."""
    with resources.files("emoface_analysis").joinpath("resources/paper_values.json").open(encoding="utf-8") as f:
        return json.load(f)


@dataclass
class Results:
    """All results as tidy DataFrames, keyed as in stats.json."""

    tables: dict[str, pd.DataFrame]
    n_participants: int
    n_trials: int


def _p_text(p: Any) -> Any:
    return p


def with_paper_values(key: str, df: pd.DataFrame, pv: dict[str, Any]) -> pd.DataFrame:
    """Add ``paper_*`` columns to one result table from the published values.

    Missing values stay NaN (the paper does not report them). p values that the paper gives only
    as a bound ("<0.05", "ns") are kept as text in ``paper_p``.
    """
    df = df.copy()
    if key == "multivariate":
        src = pv["multivariate"]
        for col in ("F", "df1", "df2", "p"):
            df[f"paper_{col}"] = [src.get(e, {}).get(col) for e in df["effect"]]
    elif key in ("main_effects", "factorial_effects"):
        src = pv["main_effects"]
        for col in ("mean_a", "mean_b", "F", "p"):
            df[f"paper_{col}"] = [src.get(e, {}).get(o, {}).get(col) for e, o in zip(df["effect"], df["outcome"])]
    elif key == "interactions":
        src = pv["interactions"]
        for col in ("df1_gg", "df2_gg", "F", "p"):
            df[f"paper_{col}"] = [src.get(e, {}).get(o, {}).get(col) for e, o in zip(df["effect"], df["outcome"])]
    elif key == "paired_tests":
        src = {(r["effect"], r["expression"], r["outcome"]): r for r in pv["paired_tests"]}
        for col in ("mean_a", "mean_b", "t", "p"):
            df[f"paper_{col}"] = [
                src.get((e, x, o), {}).get(col) for e, x, o in zip(df["effect"], df["expression"], df["outcome"])
            ]
    elif key in ("table2", "table4"):
        src = pv[key]
        cols = ("low", "high", "t", "p") if key == "table2" else ("average", "target", "quality")
        for col in cols:
            df[f"paper_{col}"] = [src.get(e, {}).get(col) for e in df["expression"]]
    elif key == "table3":
        src = pv["table3"]
        for col in ("df", "error_df", "F", "p"):
            df[f"paper_{col}"] = [src.get(o, {}).get(col) for o in df["outcome"]]
    elif key == "uniqueness_summary":
        src = pv["uniqueness"]
        df["paper"] = [src.get(e) for e in df["expression"]]
    elif key == "expression_pairwise_summary":
        src = pv["expression_pairwise"]
        df["paper"] = [src.get(o, {}).get(e) for o, e in zip(df["outcome"], df["expression"])]
    elif key == "correlation":
        src = pv["correlation"]
        for col in ("r", "n", "p"):
            df[f"paper_{col}"] = [src.get(col)]
    if "paper_p" in df.columns:
        ours = "p_gg" if "p_gg" in df.columns else "p"
        df["agrees"] = [_agrees(o, pp) for o, pp in zip(df[ours], df["paper_p"])]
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
        if t.startswith("<"):
            return float(t[1:]) <= alpha
        if t.startswith("="):
            return float(t[1:]) <= alpha
        return float(t) <= alpha
    return float(p) <= alpha


def _agrees(ours: Any, paper_p: Any, alpha: float = 0.05) -> bool | None:
    """True when our p and the paper's p fall on the same side of ``alpha``; None when the paper
    gives no p or ours is undefined."""
    sig = paper_significant(paper_p, alpha)
    if sig is None or ours is None or not np.isfinite(ours):
        return None
    return bool((ours < alpha) == sig)


def _uniqueness_summary(u: pd.DataFrame) -> pd.DataFrame:
    """Per expression: the smallest t of target vs other labels, the largest p, and the labels
    the target was not rated significantly higher than (p ≥ .05 or t ≤ 0)."""
    rows = []
    for e, g in u.groupby("expression", sort=False):
        weak = g[(g["p"] >= 0.05) | (g["t"] <= 0) | g["t"].isna()]
        rows.append(
            dict(
                expression=e,
                min_t=float(g["t"].min()),
                max_p=float(g["p"].max()),
                not_above=", ".join(weak["label"]),
                unique=bool(weak.empty),
            )
        )
    return pd.DataFrame(rows)


def _pairwise_summary(pw: pd.DataFrame) -> pd.DataFrame:
    """Per outcome and expression: against how many other expressions it differs at p < .05."""
    rows = []
    for o, g in pw.groupby("outcome", sort=False):
        exprs = sorted(set(g["a"]) | set(g["b"]))
        for e in exprs:
            h = g[(g["a"] == e) | (g["b"] == e)]
            sig = h[h["p"] < 0.05]
            others = [b if a == e else a for a, b in zip(sig["a"], sig["b"])]
            mine = float(h["mean_a"].iloc[0] if h["a"].iloc[0] == e else h["mean_b"].iloc[0])
            rows.append(dict(outcome=o, expression=e, mean=mine, n_differs=len(others), differs_from=", ".join(others)))
    return pd.DataFrame(rows)


def run_all(trials: pd.DataFrame, design: Design, progress: Callable[[str], None] | None = None) -> Results:
    """Compute every analysis of section 3.

    Returns
    -------
    Results
        ``tables`` keys: multivariate, main_effects, factorial_effects, interactions,
        paired_tests, table2, table3, table4, uniqueness, uniqueness_summary, expression_pairwise,
        correlation, each
        with the paper's values in ``paper_*`` columns where the paper gives them.
    """
    say = progress or (lambda _m: None)
    A.check_paper_design(design)
    cells = A.cell_means(trials, design)
    pv = paper_values()
    t: dict[str, pd.DataFrame] = {}
    say("multivariate tests (Hotelling T², 13 outcomes)")
    t["multivariate"] = A.multivariate_tests(cells, design)
    say("univariate main effects: morphology, view")
    t["main_effects"] = pd.concat([A.main_effects(cells, design, f) for f in ("morphology", "view")], ignore_index=True)
    say("univariate distance × intensity")
    t["factorial_effects"] = A.factorial_effects(cells, design)
    say("expression × factor interactions (Greenhouse–Geisser)")
    t["interactions"] = pd.concat(
        [A.expression_interactions(cells, design, f) for f in ("morphology", "view", "distance", "intensity")],
        ignore_index=True,
    )
    say("paired t-tests per expression")
    t["paired_tests"] = pd.concat(
        [A.paired_tests(cells, design, f) for f in ("morphology", "view", "distance", "intensity")], ignore_index=True
    )
    say("Table 2, Table 3, Table 4, uniqueness")
    t["table2"] = A.table2(cells, design)
    t["table3"] = A.table3(cells, design)
    t["table4"] = A.table4(cells, design)
    t["uniqueness"] = A.uniqueness(cells, design)
    t["uniqueness_summary"] = _uniqueness_summary(t["uniqueness"])
    say("expression pairwise comparisons (naturalness, target intensity, nrShows)")
    t["expression_pairwise"] = A.expression_pairwise(cells, design)
    t["expression_pairwise_summary"] = _pairwise_summary(t["expression_pairwise"])
    say("correlation naturalness × target intensity")
    t["correlation"] = A.correlation(trials)
    for k in list(t):
        t[k] = with_paper_values(k, t[k], pv)
    return Results(tables=t, n_participants=int(trials["participant"].nunique()), n_trials=len(trials))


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

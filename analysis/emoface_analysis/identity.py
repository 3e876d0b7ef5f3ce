"""Head identity as a factor: the catalogue head (or its sex, age, ancestry) a trial showed.

When a protocol's head samples the head catalogue (a list or a query, docs/study.md), every trial
of such a condition records the head shown (``identity``; the tidy columns ``head_id``,
``head_sex``, ``head_age``, ``head_ancestry``). :func:`identity_tests` then asks, like the paper's
morphology test (:func:`.multivariate.multivariate_tests`), whether the 13 independent outcomes
differ between identities, with Hotelling's T² on the participants' means over the expressions:

* **between participants** (each participant saw one level of the factor, e.g. one head of the
  sample): a one-way MANOVA of the participants' means by level, Hotelling–Lawley trace; its F is
  R's ``summary.manova(test = "Hotelling-Lawley")``; with two levels it is the exact two-sample
  Hotelling's T² (``T2`` = (N − k) × trace);
* **within participants** (every participant saw every level, in different conditions): as the
  morphology test, a one-sample Hotelling's T² that the participants' contrast scores (each level
  minus the first, all outcomes side by side) are zero, F((k − 1) p, n − (k − 1) p).

Participants who saw some but not all levels of a within factor are left out of it (``n``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from .multivariate import hotelling_one_sample
from .tidy import Design

__all__ = ["IDENTITY_FACTORS", "identity_means", "hotelling_lawley", "identity_tests"]

#: Factor name → its tidy column.
IDENTITY_FACTORS = {"head": "head_id", "sex": "head_sex", "age": "head_age", "ancestry": "head_ancestry"}

_COLUMNS = ["factor", "design", "levels", "n", "trace", "T2", "F", "df1", "df2", "p", "dropped", "note"]


def identity_means(trials: pd.DataFrame, design: Design, factor: str) -> pd.DataFrame:
    """Participant × level means of the multivariate outcomes over the trials that showed a
    catalogue head: cell means (participant × condition × expression) first, then their mean per
    level, each cell weighted equally. Indexed by (participant, level), sorted."""
    col = IDENTITY_FACTORS[factor]
    shown = trials[trials[col].notna()]
    cells = shown.groupby(["participant", col, "condition_id", "expression"], sort=True)[design.mv_outcomes].mean()
    return cells.groupby(level=["participant", col], sort=True).mean().rename_axis(["participant", "level"])


def hotelling_lawley(y: np.ndarray, groups: np.ndarray) -> dict:
    """One-way MANOVA of the rows of ``y`` (N × p) by ``groups``: the Hotelling–Lawley trace of
    E⁻¹H and R's F approximation (exact when there are two groups)::

        # R: summary(manova(Y ~ group), test = "Hotelling-Lawley")

    Returns trace, T2 = (N − k) × trace, F, df1, df2, p.
    """
    levels = pd.unique(groups)
    n, p = y.shape
    k = len(levels)
    mean = y.mean(axis=0)
    E = np.zeros((p, p))
    H = np.zeros((p, p))
    for g in levels:
        yg = y[groups == g]
        d = yg - yg.mean(axis=0)
        E += d.T @ d
        m = (yg.mean(axis=0) - mean)[:, None]
        H += len(yg) * (m @ m.T)
    q, v = k - 1, n - k
    trace = float(np.trace(np.linalg.solve(E, H)))
    # R's stats:::Hotelling (summary.manova): s = min(p, q), m = (|p − q| − 1)/2, n = (v − p − 1)/2
    s = min(p, q)
    m_ = 0.5 * (abs(p - q) - 1)
    n_ = 0.5 * (v - p - 1)
    df1 = s * (2 * m_ + s + 1)
    df2 = 2 * (s * n_ + 1)
    F = df2 * trace / s / s / (2 * m_ + s + 1)
    return dict(trace=trace, T2=v * trace, F=F, df1=df1, df2=df2, p=float(stats.f.sf(F, df1, df2)))


def _between(means: pd.DataFrame, outcomes: list[str]) -> dict:
    y = means.reset_index()
    keep = [c for c in outcomes if (y.groupby("level")[c].std(ddof=1).fillna(0) > 0).any()]
    dropped = [c for c in outcomes if c not in keep]
    k = y["level"].nunique()
    n = len(y)
    base = dict(n=n, levels=k, dropped=",".join(dropped))
    if n - k < len(keep) or k < 2:
        return dict(base, note=f"too few participants: {n} for {k} levels and {len(keep)} outcomes")
    return dict(base, note="", **hotelling_lawley(y[keep].to_numpy(float), y["level"].to_numpy()))


def _within(means: pd.DataFrame, outcomes: list[str]) -> dict:
    levels = sorted(means.index.get_level_values("level").unique())
    wide = means.unstack("level").dropna()  # participants who saw every level
    first = levels[0]
    base = wide.xs(first, axis=1, level="level")
    d = pd.concat({f"{lv}-{first}": wide.xs(lv, axis=1, level="level") - base for lv in levels[1:]}, axis=1)
    d.columns = [f"{a}:{b}" for a, b in d.columns]
    res = hotelling_one_sample(d)
    note = "" if np.isfinite(res["F"]) else f"too few participants: {res['n']} for {d.shape[1]} contrast scores"
    return dict(levels=len(levels), trace=res["T2"] / (res["n"] - 1) if res["n"] > 1 else np.nan, note=note, **res)


def identity_tests(
    trials: pd.DataFrame, design: Design, factors: tuple[str, ...] = tuple(IDENTITY_FACTORS)
) -> pd.DataFrame:
    """Hotelling's T² of each identity factor (head, sex, age, ancestry) on the 13 outcomes.

    Parameters
    ----------
    trials
        :func:`~.tidy.trials_frame` output.
    design
    factors
        Which of :data:`IDENTITY_FACTORS`; a factor with one level in the data is left out.

    Returns
    -------
    DataFrame
        factor, design (between / within), levels, n, trace (Hotelling–Lawley; T²/(n − 1) within),
        T2, F, df1, df2, p, dropped (zero-variance outcomes), note. Empty when no trial showed a
        catalogue head.

    Examples
    --------
    With the paper's protocol no head samples the catalogue:

    >>> identity_tests(trials, design).empty  # doctest: +SKIP
    True
    """
    rows = []
    for f in factors:
        if trials[IDENTITY_FACTORS[f]].notna().sum() == 0:
            continue
        means = identity_means(trials, design, f)
        per = means.groupby(level="participant").size()
        if means.index.get_level_values("level").nunique() < 2:
            continue
        if (per == 1).all():
            rows.append({"factor": f, "design": "between", **_between(means, design.mv_outcomes)})
        else:
            rows.append({"factor": f, "design": "within", **_within(means, design.mv_outcomes)})
    return pd.DataFrame(rows, columns=_COLUMNS)

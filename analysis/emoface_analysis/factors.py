"""Factors, conditions and the participant means every analysis starts from.

Factors and their conditions (the paper's protocol, ``broekens2010``):

============== ======================== =========================== ===================
factor         level a                  level b                     conditions
============== ======================== =========================== ===================
morphology     female (3)               male (1)                    1 vs 3
view           frontal (1)              lateral (6)                 1 vs 6
distance       1 m (1, 4)               3 m (2, 5)                  2 × 2 with intensity
intensity      low (4, 5)               high (1, 2)                 2 × 2 with distance
============== ======================== =========================== ===================

Differences and t values are always level a − level b, the direction in which the paper reports
them (female − male, frontal − lateral, low − high).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from .tidy import Design

__all__ = ["FACTORS", "Factor", "DI_CELLS", "PROFILE_CONDITIONS", "check_paper_design", "cell_means"]

#: Conditions pooled for the expression profiles (section 3.2): male 1 m, male 3 m, female 1 m.
PROFILE_CONDITIONS = (1, 2, 3)


@dataclass(frozen=True)
class Factor:
    """A two-level factor: level a's and level b's conditions (averaged within a level)."""

    name: str
    a: str
    b: str
    a_conditions: tuple[int, ...]
    b_conditions: tuple[int, ...]


FACTORS: dict[str, Factor] = {
    "morphology": Factor("morphology", "female", "male", (3,), (1,)),
    "view": Factor("view", "frontal", "lateral", (1,), (6,)),
    "distance": Factor("distance", "1 m", "3 m", (1, 4), (2, 5)),
    "intensity": Factor("intensity", "low", "high", (4, 5), (1, 2)),
}

#: The 2 × 2 distance × intensity cells: condition id → (distance level, intensity level).
DI_CELLS = {1: ("1 m", "high"), 2: ("3 m", "high"), 4: ("1 m", "low"), 5: ("3 m", "low")}

_EXPECTED = {
    1: ("high", "male", 1.0, "frontal"),
    2: ("high", "male", 3.0, "frontal"),
    3: ("high", "female", 1.0, "frontal"),
    4: ("low", "male", 1.0, "frontal"),
    5: ("low", "male", 3.0, "frontal"),
    6: ("high", "male", 1.0, "lateral"),
}


def check_paper_design(design: Design) -> None:
    """Raise ValueError unless conditions 1–6 are the paper's (gain, head, distance, view)."""
    for cid, want in _EXPECTED.items():
        c = design.conditions.get(cid)
        if c is None:
            raise ValueError(f"protocol {design.protocol_id!r} has no condition {cid}; the paper's analyses need 1–6")
        got = (c["gain"], c["head"], float(c["distance"]), c["view"])
        if got != want:
            raise ValueError(
                f"protocol {design.protocol_id!r} condition {cid} is (gain, head, distance, view) = {got}, "
                f"the paper's analyses expect {want}"
            )


def cell_means(trials: pd.DataFrame, design: Design) -> pd.DataFrame:
    """Mean of every outcome per participant × condition × expression.

    With the paper's protocol each cell holds exactly one trial; repeated trials are averaged.
    """
    return (
        trials.groupby(["participant", "condition_id", "expression"], sort=True)[design.outcomes].mean().reset_index()
    )


# --------------------------------------------------------------------------------------------
# helpers


def _level_means(cells: pd.DataFrame, conds: tuple[int, ...], outcomes: list[str], by_expression: bool) -> pd.DataFrame:
    """Participant (× expression) means over ``conds``; only participants with every cell."""
    sub = cells[cells["condition_id"].isin(conds)]
    keys = ["participant", "expression"] if by_expression else ["participant"]
    # complete cases: every condition × expression present
    counts = sub.groupby("participant")[["condition_id", "expression"]].apply(
        lambda g: len(set(zip(g["condition_id"], g["expression"])))
    )
    n_expr = cells["expression"].nunique()
    complete = counts[counts == len(conds) * n_expr].index
    sub = sub[sub["participant"].isin(complete)]
    return sub.groupby(keys, sort=True)[outcomes].mean()


def _pair(cells: pd.DataFrame, factor: Factor, outcomes: list[str], by_expression: bool):
    a = _level_means(cells, factor.a_conditions, outcomes, by_expression)
    b = _level_means(cells, factor.b_conditions, outcomes, by_expression)
    idx = a.index.intersection(b.index)
    return a.loc[idx], b.loc[idx]


def _long_levels(a: pd.DataFrame, b: pd.DataFrame, factor: Factor, outcome: str) -> pd.DataFrame:
    # the dv is called "value": pingouin pivots on level names, which may equal an outcome's name
    la = a[[outcome]].rename(columns={outcome: "value"}).reset_index().assign(**{factor.name: factor.a})
    lb = b[[outcome]].rename(columns={outcome: "value"}).reset_index().assign(**{factor.name: factor.b})
    return pd.concat([la, lb], ignore_index=True)


def _quiet(fn, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        warnings.simplefilter("ignore", FutureWarning)
        warnings.simplefilter("ignore", UserWarning)
        return fn(*args, **kwargs)


def _paired(x: pd.Series, y: pd.Series) -> dict:
    """Paired t-test of x − y (:func:`scipy.stats.ttest_rel`) and d_z = mean / SD of x − y."""
    diff = x.to_numpy(float) - y.to_numpy(float)
    if len(diff) < 2 or np.allclose(diff, diff[0]):
        # zero variance of the differences: t is undefined
        return dict(t=np.nan, df=len(diff) - 1, p=np.nan, dz=np.nan)
    r = stats.ttest_rel(x.to_numpy(float), y.to_numpy(float))
    return dict(t=float(r.statistic), df=len(diff) - 1, p=float(r.pvalue), dz=float(diff.mean() / diff.std(ddof=1)))


def _profile_means(cells: pd.DataFrame, design: Design) -> pd.DataFrame:
    return _level_means(cells, PROFILE_CONDITIONS, design.outcomes, by_expression=True)


def _num(row: pd.Series | dict, key: str) -> float:
    """A number from a pingouin result row; NaN where pingouin left it out (it drops F and p
    when the error variance is 0, e.g. an outcome that never varies)."""
    if key not in row or pd.isna(row[key]):
        return float("nan")
    return float(row[key])

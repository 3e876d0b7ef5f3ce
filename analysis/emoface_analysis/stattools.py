"""Small helpers the analyses share: the paired t-test and pingouin plumbing."""

from __future__ import annotations

import warnings
from typing import Any, Callable

import numpy as np
import pandas as pd
from scipy import stats

__all__ = ["paired_t", "quiet", "pg_value"]


def paired_t(x: pd.Series, y: pd.Series) -> dict[str, float]:
    """Paired t-test of x − y (:func:`scipy.stats.ttest_rel`) and d_z = mean / SD of x − y.

    Returns
    -------
    dict
        t, df (n − 1), p (two-sided), dz. t, p and dz are NaN when the differences have zero
        variance (or fewer than two pairs): t is undefined.
    """
    diff = x.to_numpy(float) - y.to_numpy(float)
    if len(diff) < 2 or np.allclose(diff, diff[0]):
        return dict(t=np.nan, df=len(diff) - 1, p=np.nan, dz=np.nan)
    r = stats.ttest_rel(x.to_numpy(float), y.to_numpy(float))
    return dict(t=float(r.statistic), df=len(diff) - 1, p=float(r.pvalue), dz=float(diff.mean() / diff.std(ddof=1)))


def quiet(fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``fn(*args, **kwargs)`` with pingouin's and numpy's Runtime/Future/User warnings silenced
    (degenerate inputs give NaN results, reported as such)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        warnings.simplefilter("ignore", FutureWarning)
        warnings.simplefilter("ignore", UserWarning)
        return fn(*args, **kwargs)


def pg_value(row: pd.Series | dict, key: str) -> float:
    """A number from a pingouin result row; NaN where pingouin left it out (it drops F and p
    when the error variance is 0, e.g. an outcome that never varies)."""
    if key not in row or pd.isna(row[key]):
        return float("nan")
    return float(row[key])

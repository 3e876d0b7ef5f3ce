"""The repeated-measures multivariate tests of section 3.1 (Hotelling's T²)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pingouin as pg

from .factors import DI_CELLS, FACTORS
from .means import condition_means, factor_means
from .stattools import quiet
from .tidy import Design

__all__ = ["hotelling_one_sample", "multivariate_tests"]


def hotelling_one_sample(d: pd.DataFrame) -> dict:
    """Hotelling's T² that the mean of the rows of ``d`` (participants × outcomes) is zero.

    Uses :func:`pingouin.multivariate_ttest`; F = T² (n − p) / (p (n − 1)) on (p, n − p) df.
    Columns with zero variance make the covariance singular: they are reported and dropped.
    """
    d = d.dropna()
    keep = [c for c in d.columns if d[c].std(ddof=1) > 0]
    dropped = [c for c in d.columns if c not in keep]
    x = d[keep].to_numpy(float)
    n, p = x.shape
    if n <= p:
        return dict(T2=np.nan, F=np.nan, df1=p, df2=n - p, p=np.nan, n=n, dropped=",".join(dropped))
    res = quiet(pg.multivariate_ttest, x)
    return dict(
        T2=float(res["T2"].iloc[0]),
        F=float(res["F"].iloc[0]),
        df1=int(res["df1"].iloc[0]),
        df2=int(res["df2"].iloc[0]),
        p=float(res["pval"].iloc[0]),
        n=n,
        dropped=",".join(dropped),
    )


def _di_contrasts(cells: pd.DataFrame, outcomes: list[str]) -> dict[str, pd.DataFrame]:
    """Per participant, the 2 × 2 contrasts on means over expressions (level a − level b)."""
    m = condition_means(cells, tuple(DI_CELLS), outcomes, by_expression=False)
    return {
        # 1 m − 3 m, averaged over intensity
        "distance": (m[1] + m[4]) / 2 - (m[2] + m[5]) / 2,
        # low − high, averaged over distance
        "intensity": (m[4] + m[5]) / 2 - (m[1] + m[2]) / 2,
        # (low − high at 1 m) − (low − high at 3 m)
        "distance:intensity": (m[4] - m[1]) - (m[5] - m[2]),
    }


def multivariate_tests(cells: pd.DataFrame, design: Design) -> pd.DataFrame:
    """The repeated-measures multivariate tests of section 3.1 on the 13 independent outcomes.

    For each two-level effect (morphology, view, and distance, intensity and their interaction
    in the 2 × 2), Hotelling's T² on the participants' contrast scores of the means over the ten
    expressions: F(13, n − 13). For two-level within factors this equals SPSS's repeated-measures
    MANOVA (Pillai, Wilks, Hotelling and Roy all give the same exact F).

    Returns
    -------
    DataFrame
        effect, T2, F, df1, df2, p, n, dropped (outcomes left out for zero variance).
    """
    out = []
    for name in ("morphology", "view"):
        a, b = factor_means(cells, FACTORS[name], design.mv_outcomes, by_expression=False)
        out.append({"effect": name, **hotelling_one_sample(a - b)})
    for name, d in _di_contrasts(cells, design.mv_outcomes).items():
        out.append({"effect": name, **hotelling_one_sample(d)})
    return pd.DataFrame(out, columns=["effect", "T2", "F", "df1", "df2", "p", "n", "dropped"])

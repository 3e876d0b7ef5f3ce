"""Sample size: how many participants a study needs to detect an effect.

All methods are analytic, from noncentral distributions (no simulation):

* ``paired_t_n``: paired t-test (e.g. one row of Table 2), effect size Cohen's d of the
  differences (d_z = mean difference / SD of the differences). Power from the noncentral
  t with n − 1 df and noncentrality d √n, two-sided (:func:`pingouin.power_ttest`).
* ``hotelling_n``: the multivariate tests (Hotelling's T² on p outcomes, F(p, n − p)), effect
  size the squared Mahalanobis distance D² = δ' Σ⁻¹ δ of the mean difference vector. Power from
  the noncentral F with noncentrality n D².
* ``rm_anova_n``: a one-way repeated-measures ANOVA (Table 3, the interactions), effect size
  partial η², with the correlation between levels and the sphericity epsilon
  (:func:`pingouin.power_rm_anova`, noncentral F).

Each returns the smallest whole n whose power is at least ``power`` at ``alpha``.
"""

from __future__ import annotations

import math

import numpy as np
import pingouin as pg
from scipy import stats

__all__ = [
    "paired_t_power",
    "paired_t_n",
    "hotelling_power",
    "hotelling_n",
    "rm_anova_n",
    "unbiased_D2",
    "unbiased_dz",
    "observed_effects",
]


def _check(alpha: float, power: float) -> None:
    if not 0 < alpha < 1:
        raise ValueError(f"alpha must be in (0, 1), got {alpha}")
    if not 0 < power < 1:
        raise ValueError(f"power must be in (0, 1), got {power}")


def paired_t_power(d: float, n: int, alpha: float = 0.05) -> float:
    """Two-sided power of a paired t-test with n pairs and effect size d_z."""
    df = n - 1
    nc = abs(d) * math.sqrt(n)
    tc = stats.t.ppf(1 - alpha / 2, df)
    return float(stats.nct.sf(tc, df, nc) + stats.nct.cdf(-tc, df, nc))


def paired_t_n(d: float, alpha: float = 0.05, power: float = 0.8) -> int:
    """Participants needed for a paired t-test with effect size d_z (two-sided).

    >>> paired_t_n(0.5)
    34
    """
    _check(alpha, power)
    if d == 0:
        raise ValueError("d must not be 0: no sample size detects a zero effect")
    guess = pg.power_ttest(d=abs(d), power=power, alpha=alpha, contrast="paired")
    n = max(int(math.ceil(guess)), 2) if np.isfinite(guess) else 2
    # pingouin solves for a real n; make sure the whole number reaches the power
    while paired_t_power(d, n, alpha) < power:
        n += 1
    while n > 2 and paired_t_power(d, n - 1, alpha) >= power:
        n -= 1
    return n


def hotelling_power(D2: float, n: int, p: int = 13, alpha: float = 0.05) -> float:
    """Power of the one-sample Hotelling T² with n participants, p outcomes and effect D²."""
    if n <= p:
        return 0.0
    df1, df2 = p, n - p
    fc = stats.f.ppf(1 - alpha, df1, df2)
    return float(stats.ncf.sf(fc, df1, df2, n * D2))


def hotelling_n(D2: float, p: int = 13, alpha: float = 0.05, power: float = 0.8, n_max: int = 100000) -> int:
    """Participants needed for Hotelling's T² on p outcomes (the paper's p = 13).

    >>> hotelling_n(1.0)
    31
    """
    _check(alpha, power)
    if D2 <= 0:
        raise ValueError("D2 must be > 0")
    n = p + 1
    while hotelling_power(D2, n, p, alpha) < power:
        n += 1
        if n > n_max:
            raise ValueError(f"more than {n_max} participants needed")
    return n


def rm_anova_n(
    eta2: float, levels: int, corr: float = 0.5, epsilon: float = 1.0, alpha: float = 0.05, power: float = 0.8
) -> int:
    """Participants needed for a one-way repeated-measures ANOVA (partial η², k levels)."""
    _check(alpha, power)
    n = pg.power_rm_anova(eta_squared=eta2, m=levels, power=power, alpha=alpha, corr=corr, epsilon=epsilon)
    return int(math.ceil(n))


def unbiased_D2(T2: float, n: int, p: int) -> float:
    """Unbiased estimate of the population D² from a one-sample Hotelling T², truncated at 0.

    E[T²] = n (n − 1) / (n − p − 2) · (D² + p / n), so D² ≈ T² (n − p − 2) / (n (n − 1)) − p / n.
    The plain T² / n is far too large with many outcomes and few participants (13 and 19 here).
    """
    if n <= p + 2:
        return float("nan")
    return max(0.0, T2 * (n - p - 2) / (n * (n - 1)) - p / n)


def unbiased_dz(t: float, n: int) -> float:
    """d_z = t / √n with the small-sample correction J = 1 − 3 / (4 (n − 1) − 1)."""
    return t / math.sqrt(n) * (1 - 3 / (4 * (n - 1) - 1))


def observed_effects(results_tables) -> dict:
    """Effect sizes observed in a data set, to plan the next study, bias-corrected:
    D² of each multivariate test (:func:`unbiased_D2`) and d_z of each Table 2 row
    (:func:`unbiased_dz`)."""
    mv = results_tables["multivariate"]
    t2 = results_tables["table2"]
    return {
        "multivariate_D2": {
            r.effect: unbiased_D2(float(r.T2), int(r.n), int(r.df1)) for r in mv.itertuples() if np.isfinite(r.T2)
        },
        "table2_dz": {r.expression: unbiased_dz(float(r.t), int(r.n)) for r in t2.itertuples() if np.isfinite(r.t)},
    }

"""Section 3.2 and the correlation: Tables 2–4, uniqueness, expressions compared pairwise,
naturalness × target intensity."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pingouin as pg

from .factors import FACTORS, _num, _pair, _paired, _profile_means, _quiet
from .tidy import Design

__all__ = ["table2", "table3", "table4", "uniqueness", "PAIRWISE_OUTCOMES", "expression_pairwise", "correlation"]


def table2(cells: pd.DataFrame, design: Design) -> pd.DataFrame:
    """Table 2: target intensity per expression, low vs high intensity (over both distances).

    Returns
    -------
    DataFrame
        expression, low, high, t (low − high), df, p, n.
    """
    f = FACTORS["intensity"]
    a, b = _pair(cells, f, ["target_intensity"], by_expression=True)
    rows = []
    for e in design.expressions:
        if e not in design.labels:
            continue
        lo, hi = a.xs(e, level="expression")["target_intensity"], b.xs(e, level="expression")["target_intensity"]
        r = _paired(lo, hi)
        rows.append(
            dict(expression=e, low=float(lo.mean()), high=float(hi.mean()), t=r["t"], df=r["df"], p=r["p"], n=len(lo))
        )
    return pd.DataFrame(rows)


def table3(cells: pd.DataFrame, design: Design) -> pd.DataFrame:
    """Table 3: one-way repeated-measures ANOVA of expression on every outcome, GG corrected.

    On the participant × expression means over conditions 1, 2 and 3
    (:func:`pingouin.rm_anova` with ``correction=True``).

    Returns
    -------
    DataFrame
        outcome, df (GG), error_df (GG), F, p (GG), eps, df1, df2 (uncorrected), p_unc, n.
    """
    prof = _profile_means(cells, design).reset_index()
    n = prof["participant"].nunique()
    rows = []
    for o in design.outcomes:
        d = prof[["participant", "expression", o]].rename(columns={o: "value"})
        aov = _quiet(pg.rm_anova, data=d, dv="value", within="expression", subject="participant", correction=True)
        r = aov.iloc[0]
        eps = _num(r, "eps")
        rows.append(
            dict(
                outcome=o,
                df=float(r["ddof1"]) * eps,
                error_df=float(r["ddof2"]) * eps,
                F=_num(r, "F"),
                p=_num(r, "p-GG-corr") if np.isfinite(_num(r, "p-GG-corr")) else _num(r, "p-unc"),
                eps=eps,
                df1=int(r["ddof1"]),
                df2=int(r["ddof2"]),
                p_unc=_num(r, "p-unc"),
                n=n,
            )
        )
    return pd.DataFrame(rows)


def table4(cells: pd.DataFrame, design: Design) -> pd.DataFrame:
    """Table 4: per expression, average intensity, target intensity and quality.

    quality = target / (average × number of labels): the share of all perceived intensity that
    went to the target label. Means over participants of conditions 1, 2, 3.

    Returns
    -------
    DataFrame
        expression, average, target, quality, n.
    """
    prof = _profile_means(cells, design)
    g = prof.groupby(level="expression")
    avg, tgt = g["mean_intensity"].mean(), g["target_intensity"].mean()
    n = prof.index.get_level_values("participant").nunique()
    rows = [
        dict(
            expression=e,
            average=float(avg[e]),
            target=float(tgt[e]),
            quality=float(tgt[e] / (avg[e] * len(design.labels))),
            n=n,
        )
        for e in design.expressions
        if e in design.labels
    ]
    return pd.DataFrame(rows)


def uniqueness(cells: pd.DataFrame, design: Design) -> pd.DataFrame:
    """Per expression, paired t-tests of the target label against every other label.

    On the participant × expression means over conditions 1, 2, 3. t > 0: the target label was
    rated higher.

    Returns
    -------
    DataFrame
        expression, label, target_mean, label_mean, t, df, p, n.
    """
    prof = _profile_means(cells, design)
    rows = []
    for e in design.expressions:
        if e not in design.labels:
            continue
        pe = prof.xs(e, level="expression")
        for lab in design.labels:
            if lab == e:
                continue
            r = _paired(pe[e], pe[lab])
            rows.append(
                dict(
                    expression=e,
                    label=lab,
                    target_mean=float(pe[e].mean()),
                    label_mean=float(pe[lab].mean()),
                    t=r["t"],
                    df=r["df"],
                    p=r["p"],
                    n=len(pe),
                )
            )
    return pd.DataFrame(rows)


#: Outcomes whose expression-by-expression comparisons section 3.2 discusses (Figs. 5, 6, 9).
PAIRWISE_OUTCOMES = ("naturalness", "target_intensity", "nrShows")


def expression_pairwise(
    cells: pd.DataFrame, design: Design, outcomes: tuple[str, ...] = PAIRWISE_OUTCOMES
) -> pd.DataFrame:
    """Paired t-tests between every two expressions on an outcome (conditions 1–3).

    :func:`pingouin.pairwise_tests` (within = expression, no p adjustment, as in the paper),
    for e.g. "enthusiasm is perceived far less natural than the other expressions".

    Returns
    -------
    DataFrame
        outcome, a, b, mean_a, mean_b, t (a − b), df, p, n.
    """
    prof = _profile_means(cells, design).reset_index()
    n = prof["participant"].nunique()
    rows = []
    for o in outcomes:
        d = prof[["participant", "expression", o]].rename(columns={o: "value"})
        means = d.groupby("expression")["value"].mean()
        res = _quiet(pg.pairwise_tests, data=d, dv="value", within="expression", subject="participant", padjust="none")
        for r in res.to_dict("records"):
            rows.append(
                dict(
                    outcome=o,
                    a=r["A"],
                    b=r["B"],
                    mean_a=float(means[r["A"]]),
                    mean_b=float(means[r["B"]]),
                    t=_num(r, "T"),
                    df=int(round(float(r["dof"]))),
                    p=_num(r, "p-unc"),
                    n=n,
                )
            )
    return pd.DataFrame(rows)


def correlation(trials: pd.DataFrame) -> pd.DataFrame:
    """Pearson r across participants between mean naturalness and mean target intensity.

    Each participant's means over all their real trials (all conditions and expressions);
    :func:`pingouin.corr`.

    Returns
    -------
    DataFrame
        x, y, r, n, p, ci95_low, ci95_high.
    """
    m = trials.groupby("participant")[["naturalness", "target_intensity"]].mean().dropna()
    r = _quiet(pg.corr, m["naturalness"], m["target_intensity"], method="pearson")
    ci = r["CI95%"].iloc[0]
    return pd.DataFrame(
        [
            dict(
                x="naturalness",
                y="target_intensity",
                r=float(r["r"].iloc[0]),
                n=int(r["n"].iloc[0]),
                p=float(r["p-val"].iloc[0]),
                ci95_low=float(ci[0]),
                ci95_high=float(ci[1]),
            )
        ]
    )

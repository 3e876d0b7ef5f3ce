"""Section 3.2 and the correlation: Tables 2–4, uniqueness, expressions compared pairwise (and
their per-expression summaries), naturalness × target intensity."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pingouin as pg

from .factors import FACTORS
from .means import factor_means, participant_means, profile_means
from .stattools import paired_t, pg_value, quiet
from .tidy import Design

__all__ = [
    "table2",
    "table3",
    "table4",
    "uniqueness",
    "uniqueness_summary",
    "PAIRWISE_OUTCOMES",
    "expression_pairwise",
    "expression_pairwise_summary",
    "correlation",
]


def table2(cells: pd.DataFrame, design: Design) -> pd.DataFrame:
    """Table 2: target intensity per expression, low vs high intensity (over both distances).

    Returns
    -------
    DataFrame
        expression, low, high, t (low − high), df, p, n.
    """
    f = FACTORS["intensity"]
    a, b = factor_means(cells, f, ["target_intensity"], by_expression=True)
    rows = []
    for e in design.expressions:
        if e not in design.labels:
            continue
        lo, hi = a.xs(e, level="expression")["target_intensity"], b.xs(e, level="expression")["target_intensity"]
        r = paired_t(lo, hi)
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
    prof = profile_means(cells, design.outcomes).reset_index()
    n = prof["participant"].nunique()
    rows = []
    for o in design.outcomes:
        d = prof[["participant", "expression", o]].rename(columns={o: "value"})
        aov = quiet(pg.rm_anova, data=d, dv="value", within="expression", subject="participant", correction=True)
        r = aov.iloc[0]
        eps = pg_value(r, "eps")
        rows.append(
            dict(
                outcome=o,
                df=float(r["ddof1"]) * eps,
                error_df=float(r["ddof2"]) * eps,
                F=pg_value(r, "F"),
                p=pg_value(r, "p-GG-corr") if np.isfinite(pg_value(r, "p-GG-corr")) else pg_value(r, "p-unc"),
                eps=eps,
                df1=int(r["ddof1"]),
                df2=int(r["ddof2"]),
                p_unc=pg_value(r, "p-unc"),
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
    prof = profile_means(cells, design.outcomes)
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
    prof = profile_means(cells, design.outcomes)
    rows = []
    for e in design.expressions:
        if e not in design.labels:
            continue
        pe = prof.xs(e, level="expression")
        for lab in design.labels:
            if lab == e:
                continue
            r = paired_t(pe[e], pe[lab])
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
    prof = profile_means(cells, design.outcomes).reset_index()
    n = prof["participant"].nunique()
    rows = []
    for o in outcomes:
        d = prof[["participant", "expression", o]].rename(columns={o: "value"})
        means = d.groupby("expression")["value"].mean()
        res = quiet(pg.pairwise_tests, data=d, dv="value", within="expression", subject="participant", padjust="none")
        for r in res.to_dict("records"):
            rows.append(
                dict(
                    outcome=o,
                    a=r["A"],
                    b=r["B"],
                    mean_a=float(means[r["A"]]),
                    mean_b=float(means[r["B"]]),
                    t=pg_value(r, "T"),
                    df=int(round(float(r["dof"]))),
                    p=pg_value(r, "p-unc"),
                    n=n,
                )
            )
    return pd.DataFrame(rows)


def uniqueness_summary(u: pd.DataFrame) -> pd.DataFrame:
    """Per expression of :func:`uniqueness` ``u``: the smallest t of target vs other labels, the
    largest p, and the labels the target was not rated significantly higher than (p ≥ .05 or
    t ≤ 0).

    Returns
    -------
    DataFrame
        expression, min_t, max_p, not_above (comma-separated labels), unique (not_above empty).
    """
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


def expression_pairwise_summary(pw: pd.DataFrame) -> pd.DataFrame:
    """Per outcome and expression of :func:`expression_pairwise` ``pw``: the expressions it
    differs from at p < .05.

    Returns
    -------
    DataFrame
        outcome, expression, mean, n_differs, differs_from (comma-separated expressions).
    """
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


def correlation(cells: pd.DataFrame, design: Design) -> pd.DataFrame:
    """Pearson r across participants between mean naturalness and mean target intensity.

    Each participant's means over all their cells (every condition and expression in
    ``cells``; participants missing a cell are left out, as in every analysis);
    :func:`pingouin.corr`.

    Returns
    -------
    DataFrame
        x, y, r, n, p, ci95_low, ci95_high.
    """
    conds = tuple(sorted(cells["condition_id"].unique()))
    m = participant_means(cells, conds, ["naturalness", "target_intensity"], by_expression=False).dropna()
    r = quiet(pg.corr, m["naturalness"], m["target_intensity"], method="pearson")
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

"""The paper's analyses (Broekens, Qu & Brinkman, section 3), one function per analysis.

Every function takes the cell means (:func:`cell_means`: one row per participant × condition ×
expression) and returns a tidy DataFrame with fixed columns. Participants missing a cell an
analysis needs are left out of that analysis (complete cases, as SPSS does); the ``n`` column
says how many took part.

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
import pingouin as pg
from scipy import stats

from .tidy import Design

__all__ = [
    "FACTORS",
    "Factor",
    "check_paper_design",
    "cell_means",
    "hotelling_one_sample",
    "multivariate_tests",
    "main_effects",
    "factorial_effects",
    "expression_interactions",
    "paired_tests",
    "table2",
    "table3",
    "table4",
    "uniqueness",
    "expression_pairwise",
    "correlation",
    "PROFILE_CONDITIONS",
]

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


# --------------------------------------------------------------------------------------------
# multivariate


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
    res = _quiet(pg.multivariate_ttest, x)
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
    m = {cid: _level_means(cells, (cid,), outcomes, False) for cid in DI_CELLS}
    idx = m[1].index
    for cid in DI_CELLS:
        idx = idx.intersection(m[cid].index)
    m = {cid: v.loc[idx] for cid, v in m.items()}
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
        a, b = _pair(cells, FACTORS[name], design.mv_outcomes, by_expression=False)
        out.append({"effect": name, **hotelling_one_sample(a - b)})
    for name, d in _di_contrasts(cells, design.mv_outcomes).items():
        out.append({"effect": name, **hotelling_one_sample(d)})
    return pd.DataFrame(out, columns=["effect", "T2", "F", "df1", "df2", "p", "n", "dropped"])


# --------------------------------------------------------------------------------------------
# univariate


def _rm_row(aov: pd.DataFrame, source: str) -> pd.Series:
    return aov.set_index("Source").loc[source]


def main_effects(cells: pd.DataFrame, design: Design, factor: str) -> pd.DataFrame:
    """Univariate main effect of a two-level factor on every outcome: F(1, n − 1).

    A one-way repeated-measures ANOVA (:func:`pingouin.rm_anova`) on participant means over
    the ten expressions; the same F as the factor's main effect in the factor × expression ANOVA.

    Returns
    -------
    DataFrame
        effect, outcome, mean_a, mean_b, F, df1, df2, p, n (mean_a/mean_b: level a and b means).
    """
    f = FACTORS[factor]
    a, b = _pair(cells, f, design.outcomes, by_expression=False)
    rows = []
    for o in design.outcomes:
        long = _long_levels(a, b, f, o)
        aov = _quiet(pg.rm_anova, data=long, dv="value", within=f.name, subject="participant", detailed=True)
        r = _rm_row(aov, f.name)
        err = _rm_row(aov, "Error")
        rows.append(
            dict(
                effect=factor,
                outcome=o,
                mean_a=float(a[o].mean()),
                mean_b=float(b[o].mean()),
                F=float(r["F"]),
                df1=int(r["DF"]),
                df2=int(err["DF"]),
                p=float(r["p-unc"]),
                n=len(a),
            )
        )
    return pd.DataFrame(rows)


def factorial_effects(cells: pd.DataFrame, design: Design) -> pd.DataFrame:
    """Univariate distance × intensity effects on every outcome (conditions 1, 2, 4, 5).

    Two-way repeated-measures ANOVA (:func:`pingouin.rm_anova`, within = distance, intensity) on
    participant means over the ten expressions. All effects are F(1, n − 1).

    Returns
    -------
    DataFrame
        effect (distance, intensity, distance:intensity), outcome, mean_a, mean_b, F, df1, df2, p, n.
        For the interaction, mean_a/mean_b are the low − high differences at 1 m and at 3 m.
    """
    m = {cid: _level_means(cells, (cid,), design.outcomes, False) for cid in DI_CELLS}
    idx = m[1].index
    for cid in DI_CELLS:
        idx = idx.intersection(m[cid].index)
    rows = []
    for o in design.outcomes:
        long = pd.concat(
            [
                m[cid].loc[idx, [o]].rename(columns={o: "value"}).reset_index().assign(distance=dl, intensity=il)
                for cid, (dl, il) in DI_CELLS.items()
            ],
            ignore_index=True,
        )
        aov = _quiet(pg.rm_anova, data=long, dv="value", within=["distance", "intensity"], subject="participant")
        aov = aov.set_index("Source")
        means = {
            "distance": ((m[1][o] + m[4][o]) / 2, (m[2][o] + m[5][o]) / 2),
            "intensity": ((m[4][o] + m[5][o]) / 2, (m[1][o] + m[2][o]) / 2),
            "distance:intensity": (m[4][o] - m[1][o], m[5][o] - m[2][o]),
        }
        for eff, src in (
            ("distance", "distance"),
            ("intensity", "intensity"),
            ("distance:intensity", "distance * intensity"),
        ):
            r = aov.loc[src]
            ma, mb = means[eff]
            rows.append(
                dict(
                    effect=eff,
                    outcome=o,
                    mean_a=float(ma.loc[idx].mean()),
                    mean_b=float(mb.loc[idx].mean()),
                    F=float(r["F"]),
                    df1=int(r["ddof1"]),
                    df2=int(r["ddof2"]),
                    p=float(r["p-unc"]),
                    n=len(idx),
                )
            )
    return pd.DataFrame(rows)


def expression_interactions(cells: pd.DataFrame, design: Design, factor: str) -> pd.DataFrame:
    """Expression × factor interaction on every outcome, Greenhouse–Geisser corrected.

    Two-way repeated-measures ANOVA (:func:`pingouin.rm_anova`, within = factor, expression) on
    the participant × level × expression means (for distance and intensity, averaged over the
    other factor of the 2 × 2, which gives the same interaction as the three-way ANOVA).

    Returns
    -------
    DataFrame
        effect, outcome, F, df1, df2 (uncorrected), eps (GG), df1_gg, df2_gg, p (uncorrected),
        p_gg, n.
    """
    f = FACTORS[factor]
    a, b = _pair(cells, f, design.outcomes, by_expression=True)
    n = a.index.get_level_values("participant").nunique()
    rows = []
    for o in design.outcomes:
        long = _long_levels(a, b, f, o)
        aov = _quiet(pg.rm_anova, data=long, dv="value", within=[f.name, "expression"], subject="participant")
        r = aov.set_index("Source").loc[f"{f.name} * expression"]
        eps = float(r["eps"])
        rows.append(
            dict(
                effect=f"{factor}:expression",
                outcome=o,
                F=float(r["F"]),
                df1=int(r["ddof1"]),
                df2=int(r["ddof2"]),
                eps=eps,
                df1_gg=float(r["ddof1"]) * eps,
                df2_gg=float(r["ddof2"]) * eps,
                p=float(r["p-unc"]),
                p_gg=float(r["p-GG-corr"]),
                n=n,
            )
        )
    return pd.DataFrame(rows)


def _paired(x: pd.Series, y: pd.Series) -> dict:
    """Paired t-test of x − y (:func:`scipy.stats.ttest_rel`) and d_z = mean / SD of x − y."""
    diff = x.to_numpy(float) - y.to_numpy(float)
    if len(diff) < 2 or np.allclose(diff, diff[0]):
        # zero variance of the differences: t is undefined
        return dict(t=np.nan, df=len(diff) - 1, p=np.nan, dz=np.nan)
    r = stats.ttest_rel(x.to_numpy(float), y.to_numpy(float))
    return dict(t=float(r.statistic), df=len(diff) - 1, p=float(r.pvalue), dz=float(diff.mean() / diff.std(ddof=1)))


def paired_tests(cells: pd.DataFrame, design: Design, factor: str) -> pd.DataFrame:
    """Paired t-tests (level a − level b) per expression and outcome: t(n − 1).

    Returns
    -------
    DataFrame
        effect, expression, outcome, mean_a, mean_b, t, df, p, dz (Cohen's d of the differences), n.
    """
    f = FACTORS[factor]
    a, b = _pair(cells, f, design.outcomes, by_expression=True)
    rows = []
    for e in design.expressions:
        ae, be = a.xs(e, level="expression"), b.xs(e, level="expression")
        for o in design.outcomes:
            rows.append(
                dict(
                    effect=factor,
                    expression=e,
                    outcome=o,
                    mean_a=float(ae[o].mean()),
                    mean_b=float(be[o].mean()),
                    **_paired(ae[o], be[o]),
                    n=len(ae),
                )
            )
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------------------------
# tables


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


def _profile_means(cells: pd.DataFrame, design: Design) -> pd.DataFrame:
    return _level_means(cells, PROFILE_CONDITIONS, design.outcomes, by_expression=True)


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
        eps = float(r["eps"])
        rows.append(
            dict(
                outcome=o,
                df=float(r["ddof1"]) * eps,
                error_df=float(r["ddof2"]) * eps,
                F=float(r["F"]),
                p=float(r["p-GG-corr"]) if "p-GG-corr" in r else float(r["p-unc"]),
                eps=eps,
                df1=int(r["ddof1"]),
                df2=int(r["ddof2"]),
                p_unc=float(r["p-unc"]),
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
                    t=float(r["T"]),
                    df=int(round(float(r["dof"]))),
                    p=float(r["p-unc"]),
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

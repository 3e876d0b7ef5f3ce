"""Univariate effects of section 3.1: main effects, the 2 × 2, expression × factor
interactions (Greenhouse–Geisser) and paired t-tests per expression."""

from __future__ import annotations

import pandas as pd
import pingouin as pg

from .factors import DI_CELLS, FACTORS, Factor
from .means import condition_means, factor_means
from .stattools import paired_t, pg_value, quiet
from .tidy import Design

__all__ = ["main_effects", "factorial_effects", "expression_interactions", "paired_tests"]


def _long_levels(a: pd.DataFrame, b: pd.DataFrame, factor: Factor, outcome: str) -> pd.DataFrame:
    # the dv is called "value": pingouin pivots on level names, which may equal an outcome's name
    la = a[[outcome]].rename(columns={outcome: "value"}).reset_index().assign(**{factor.name: factor.a})
    lb = b[[outcome]].rename(columns={outcome: "value"}).reset_index().assign(**{factor.name: factor.b})
    return pd.concat([la, lb], ignore_index=True)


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
    a, b = factor_means(cells, f, design.outcomes, by_expression=False)
    rows = []
    for o in design.outcomes:
        long = _long_levels(a, b, f, o)
        aov = quiet(pg.rm_anova, data=long, dv="value", within=f.name, subject="participant", detailed=True)
        r = _rm_row(aov, f.name)
        err = _rm_row(aov, "Error")
        rows.append(
            dict(
                effect=factor,
                outcome=o,
                mean_a=float(a[o].mean()),
                mean_b=float(b[o].mean()),
                F=pg_value(r, "F"),
                df1=int(r["DF"]),
                df2=int(err["DF"]),
                p=pg_value(r, "p-unc"),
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
    m = condition_means(cells, tuple(DI_CELLS), design.outcomes, by_expression=False)
    idx = m[1].index
    rows = []
    for o in design.outcomes:
        long = pd.concat(
            [
                m[cid].loc[idx, [o]].rename(columns={o: "value"}).reset_index().assign(distance=dl, intensity=il)
                for cid, (dl, il) in DI_CELLS.items()
            ],
            ignore_index=True,
        )
        aov = quiet(pg.rm_anova, data=long, dv="value", within=["distance", "intensity"], subject="participant")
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
                    F=pg_value(r, "F"),
                    df1=int(r["ddof1"]),
                    df2=int(r["ddof2"]),
                    p=pg_value(r, "p-unc"),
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
    a, b = factor_means(cells, f, design.outcomes, by_expression=True)
    n = a.index.get_level_values("participant").nunique()
    rows = []
    for o in design.outcomes:
        long = _long_levels(a, b, f, o)
        aov = quiet(pg.rm_anova, data=long, dv="value", within=[f.name, "expression"], subject="participant")
        r = aov.set_index("Source").loc[f"{f.name} * expression"]
        eps = pg_value(r, "eps")
        rows.append(
            dict(
                effect=f"{factor}:expression",
                outcome=o,
                F=pg_value(r, "F"),
                df1=int(r["ddof1"]),
                df2=int(r["ddof2"]),
                eps=eps,
                df1_gg=float(r["ddof1"]) * eps,
                df2_gg=float(r["ddof2"]) * eps,
                p=pg_value(r, "p-unc"),
                p_gg=pg_value(r, "p-GG-corr"),
                n=n,
            )
        )
    return pd.DataFrame(rows)


def paired_tests(cells: pd.DataFrame, design: Design, factor: str) -> pd.DataFrame:
    """Paired t-tests (level a − level b) per expression and outcome: t(n − 1).

    Returns
    -------
    DataFrame
        effect, expression, outcome, mean_a, mean_b, t, df, p, dz (Cohen's d of the differences), n.
    """
    f = FACTORS[factor]
    a, b = factor_means(cells, f, design.outcomes, by_expression=True)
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
                    **paired_t(ae[o], be[o]),
                    n=len(ae),
                )
            )
    return pd.DataFrame(rows)

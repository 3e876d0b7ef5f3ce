"""The paper's figures (section 3), one function each: ``f(cells, ax=None, ...) -> Axes``.

``cells`` is the output of :func:`emoface_analysis.means.cell_means`. Bars and points are
means over participants, with the analyses' complete-case rule (:mod:`.means`: a participant
counts only with every cell of the conditions a figure shows); error bars are 95 % confidence intervals of the mean
(t distribution, n − 1 df). Expressions are in alphabetical order, as in the paper's tables.
"""

from __future__ import annotations

from typing import Sequence

import matplotlib

matplotlib.use("Agg")  # no display needed; a no-op when a backend is already chosen
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import stats  # noqa: E402

from .factors import DI_CELLS, FACTORS, PROFILE_CONDITIONS  # noqa: E402
from .means import complete_participants, condition_means, factor_means, profile_means  # noqa: E402

__all__ = [
    "mean_ci",
    "fig2_distance_intensity",
    "fig3_target_low_high",
    "fig4_label_low_high",
    "fig5_naturalness",
    "fig6_target_average",
    "fig7_profile",
    "fig7_profiles",
    "fig8_frustration",
    "fig9_nrshows",
    "fig10_evil",
    "label_in_expressions",
    "confusion_heatmap",
]

GRAY = "#9a9a9a"
RED = "#c0392b"
BLUE = "#2e6da4"
LOW_HIGH = {"low": GRAY, "high": RED}

#: cell_means columns that are not rating labels.
_NON_LABELS = {
    "participant",
    "condition_id",
    "expression",
    "naturalness",
    "nrShows",
    "mean_intensity",
    "target_intensity",
}


def _labels(cells: pd.DataFrame) -> list[str]:
    return [c for c in cells.columns if c not in _NON_LABELS]


def _expressions(cells: pd.DataFrame) -> list[str]:
    return sorted(cells["expression"].unique())


def _ax(ax, size=(7.5, 4.0)):
    if ax is None:
        _, ax = plt.subplots(figsize=size, layout="constrained")
    return ax


def mean_ci(x: Sequence[float] | pd.Series, level: float = 0.95) -> tuple[float, float]:
    """Mean and half-width of its ``level`` confidence interval (t, n − 1 df)."""
    a = np.asarray(x, dtype=float)
    a = a[np.isfinite(a)]
    n = len(a)
    if n < 2:
        return (float(a.mean()) if n else np.nan, np.nan)
    half = stats.t.ppf(0.5 + level / 2, n - 1) * a.std(ddof=1) / np.sqrt(n)
    return float(a.mean()), float(half)


def _pe(cells: pd.DataFrame, cols) -> pd.DataFrame:
    """participant × expression means over conditions 1–3 (:func:`.means.profile_means`), as columns."""
    return profile_means(cells, cols).reset_index()


def _n_note(ax, n: int, extra: str = "") -> None:
    ax.set_title(f"n = {n} participants; error bars: 95% CI{extra}", loc="right", fontsize=8, color="#555555")


def _bars(ax, groups: list[str], series: dict[str, tuple[list[float], list[float]]], colors: dict[str, str]) -> None:
    k = len(series)
    width = 0.8 / k
    x = np.arange(len(groups))
    for i, (name, (m, h)) in enumerate(series.items()):
        ax.bar(
            x + (i - (k - 1) / 2) * width,
            m,
            width,
            yerr=h,
            color=colors[name],
            label=name,
            capsize=2,
            error_kw={"elinewidth": 0.8, "ecolor": "#333333"},
        )
    ax.set_xticks(x, groups, rotation=35, ha="right")
    ax.set_xlim(-0.6, len(groups) - 0.4)
    ax.set_xlabel("expression shown")
    ax.spines[["top", "right"]].set_visible(False)


def fig2_distance_intensity(cells: pd.DataFrame, ax=None, label: str = "sad"):
    """Fig. 2: perceived ``label`` (default sadness) over all expressions, distance × intensity.

    Participant means over the ten expressions in conditions 1, 2 (high) and 4, 5 (low).
    """
    ax = _ax(ax, (6.5, 4.2))
    cond = {("1 m", "low"): 4, ("1 m", "high"): 1, ("3 m", "low"): 5, ("3 m", "high"): 2}
    xs = {"low": 0, "high": 1}
    means = condition_means(cells, tuple(DI_CELLS), [label], by_expression=False)
    n = len(means[1])
    for dist, color, marker, dx in (("1 m", BLUE, "o", -0.03), ("3 m", RED, "s", 0.03)):
        ms, hs = [], []
        for inten in ("low", "high"):
            m, h = mean_ci(means[cond[(dist, inten)]][label])
            ms.append(m)
            hs.append(h)
        ax.errorbar(
            [xs["low"] + dx, xs["high"] + dx],
            ms,
            yerr=hs,
            color=color,
            marker=marker,
            capsize=3,
            label=f"distance {dist}",
        )
    ax.set_xticks([0, 1], ["low (1.2×)", "high (2.4×)"])
    ax.set_xlim(-0.4, 1.4)
    ax.set_xlabel("intensity (gain)")
    ax.set_ylabel(f"perceived '{label}' (0–1), mean over expressions")
    ax.set_title(f"Fig. 2  Distance × intensity on '{label}'", loc="left", fontsize=10)
    ax.legend(frameon=False)
    ax.spines[["top", "right"]].set_visible(False)
    _n_note(ax, n)
    return ax


def _low_high_bars(cells: pd.DataFrame, col: str, ax, title: str, ylabel: str):
    """Bars of ``col`` per expression at low (gray) and high (red) intensity, each level over
    both distances (participants complete in conditions 1, 2, 4, 5)."""
    ax = _ax(ax)
    exprs = _expressions(cells)
    a, b = factor_means(cells, FACTORS["intensity"], [col], by_expression=True)
    series = {}
    for name, pe in (("low", a.reset_index()), ("high", b.reset_index())):
        mh = [mean_ci(pe.loc[pe["expression"] == e, col]) for e in exprs]
        series[name] = ([m for m, _ in mh], [h for _, h in mh])
    _bars(ax, exprs, series, LOW_HIGH)
    ax.set_ylim(0, 1)
    ax.set_ylabel(ylabel)
    ax.set_title(title, loc="left", fontsize=10)
    ax.legend(title="intensity", frameon=False, loc="upper left", ncols=2)
    _n_note(ax, a.index.get_level_values("participant").nunique())
    return ax


def fig3_target_low_high(cells: pd.DataFrame, ax=None):
    """Fig. 3: target intensity per expression at low (gray) and high (red) intensity, 95 % CIs.

    Each level averaged over both distances (low: conditions 4, 5; high: 1, 2).
    """
    title = "Fig. 3  Target intensity, low vs high intensity"
    return _low_high_bars(cells, "target_intensity", ax, title, "target intensity (0–1)")


def fig4_label_low_high(cells: pd.DataFrame, ax=None, label: str = "angry"):
    """Fig. 4: a typical intensity effect: perceived ``label`` (default anger) in every
    expression at low (gray) and high (red) intensity, each over both distances."""
    title = f"Fig. 4  Intensity effect on perceived '{label}'"
    return _low_high_bars(cells, label, ax, title, f"perceived '{label}' (0–1)")


def _single(cells, col, ax, title, ylabel, color=BLUE, ylim=(0, 1)):
    ax = _ax(ax)
    exprs = _expressions(cells)
    pe = _pe(cells, [col])
    mh = [mean_ci(pe.loc[pe["expression"] == e, col]) for e in exprs]
    _bars(ax, exprs, {col: ([m for m, _ in mh], [h for _, h in mh])}, {col: color})
    if ylim:
        ax.set_ylim(*ylim)
    ax.set_ylabel(ylabel)
    ax.set_title(title, loc="left", fontsize=10)
    _n_note(ax, pe["participant"].nunique(), "; conditions 1–3")
    return ax


def fig5_naturalness(cells: pd.DataFrame, ax=None):
    """Fig. 5: perceived naturalness per expression (conditions 1, 2, 3 pooled)."""
    return _single(cells, "naturalness", ax, "Fig. 5  Perceived naturalness", "naturalness (0–1)", color="#4a8c5c")


def fig6_target_average(cells: pd.DataFrame, ax=None):
    """Fig. 6: target intensity and average intensity (mean of the ten labels) per expression.

    Conditions 1, 2, 3 pooled.
    """
    ax = _ax(ax)
    exprs = _expressions(cells)
    pe = _pe(cells, ["target_intensity", "mean_intensity"])
    series = {}
    for col, name in (("target_intensity", "target intensity"), ("mean_intensity", "average intensity (10 labels)")):
        mh = [mean_ci(pe.loc[pe["expression"] == e, col]) for e in exprs]
        series[name] = ([m for m, _ in mh], [h for _, h in mh])
    _bars(ax, exprs, series, {"target intensity": RED, "average intensity (10 labels)": GRAY})
    ax.set_ylim(0, 1)
    ax.set_ylabel("perceived intensity (0–1)")
    ax.set_title("Fig. 6  Target and average intensity", loc="left", fontsize=10)
    ax.legend(frameon=False, loc="upper left", ncols=2)
    _n_note(ax, pe["participant"].nunique(), "; conditions 1–3")
    return ax


def fig7_profile(cells: pd.DataFrame, expression: str, ax=None):
    """Fig. 7a–j: the rating profile of one expression: every label's mean rating (conditions 1–3).

    The target label (the expression's own) is drawn in red.
    """
    ax = _ax(ax, (5.0, 3.2))
    labels = sorted(_labels(cells))
    pe = _pe(cells, labels)
    pe = pe[pe["expression"] == expression]
    mh = [mean_ci(pe[lab]) for lab in labels]
    colors = [RED if lab == expression else GRAY for lab in labels]
    x = np.arange(len(labels))
    ax.bar(
        x,
        [m for m, _ in mh],
        yerr=[h for _, h in mh],
        color=colors,
        capsize=2,
        error_kw={"elinewidth": 0.8, "ecolor": "#333333"},
    )
    ax.set_xticks(x, labels, rotation=45, ha="right", fontsize=8)
    ax.set_ylim(0, 1)
    ax.set_ylabel("rating (0–1)", fontsize=8)
    ax.set_title(f"expression: {expression}", loc="left", fontsize=9)
    ax.spines[["top", "right"]].set_visible(False)
    return ax


def fig7_profiles(cells: pd.DataFrame):
    """Fig. 7a–j on one figure (2 × 5 panels). Returns the Figure."""
    exprs = _expressions(cells)
    ncols = 5
    nrows = int(np.ceil(len(exprs) / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(16, 3.4 * nrows), layout="constrained", sharey=True)
    axes = np.atleast_1d(axes).ravel()
    for i, (ax, e) in enumerate(zip(axes, exprs)):
        fig7_profile(cells, e, ax=ax)
        ax.set_title(f"7{chr(ord('a') + i)}  {e}", loc="left", fontsize=10)
        if i % ncols:
            ax.set_ylabel("")
    for ax in axes[len(exprs) :]:
        ax.set_visible(False)
    n = len(complete_participants(cells, PROFILE_CONDITIONS))
    fig.suptitle(
        f"Fig. 7  Rating profile of each expression (red: the target label; n = {n}, conditions 1–3, 95% CI)",
        x=0.01,
        ha="left",
        fontsize=11,
    )
    return fig


def label_in_expressions(cells: pd.DataFrame, label: str, ax=None, title: str | None = None):
    """The perception of one label in every expression (conditions 1–3), the label's own
    expression in red."""
    ax = _ax(ax)
    exprs = _expressions(cells)
    pe = _pe(cells, [label])
    mh = [mean_ci(pe.loc[pe["expression"] == e, label]) for e in exprs]
    x = np.arange(len(exprs))
    ax.bar(
        x,
        [m for m, _ in mh],
        yerr=[h for _, h in mh],
        color=[RED if e == label else GRAY for e in exprs],
        capsize=2,
        error_kw={"elinewidth": 0.8, "ecolor": "#333333"},
    )
    ax.set_xticks(x, exprs, rotation=35, ha="right")
    ax.set_ylim(0, 1)
    ax.set_xlabel("expression shown")
    ax.set_ylabel(f"perceived '{label}' (0–1)")
    ax.set_title(title or f"Perceived '{label}' in every expression", loc="left", fontsize=10)
    ax.spines[["top", "right"]].set_visible(False)
    _n_note(ax, pe["participant"].nunique(), "; conditions 1–3")
    return ax


def fig8_frustration(cells: pd.DataFrame, ax=None):
    """Fig. 8: perceived frustration in every expression."""
    return label_in_expressions(cells, "frustrated", ax, "Fig. 8  Perceived 'frustrated' in every expression")


def fig10_evil(cells: pd.DataFrame, ax=None):
    """Fig. 10: perceived evil in every expression."""
    return label_in_expressions(cells, "evil", ax, "Fig. 10  Perceived 'evil' in every expression")


def fig9_nrshows(cells: pd.DataFrame, ax=None):
    """Fig. 9: nrShows (first show + replays) per expression, conditions 1–3."""
    ax = _single(
        cells,
        "nrShows",
        ax,
        "Fig. 9  Difficulty: nrShows",
        "nrShows (1 = seen once, no replay)",
        color="#8e6c8a",
        ylim=None,
    )
    ax.set_ylim(bottom=0)
    return ax


def confusion_heatmap(cells: pd.DataFrame, ax=None):
    """Confusion-style heatmap: mean rating (0–1) of every label (columns) for every expression
    shown (rows), conditions 1–3. The diagonal is the target intensity."""
    ax = _ax(ax, (7.5, 6.2))
    labels = sorted(_labels(cells))
    exprs = _expressions(cells)
    pe = _pe(cells, labels)
    m = pe.groupby("expression")[labels].mean().reindex(exprs)
    im = ax.imshow(m.to_numpy(), cmap="Reds", vmin=0, vmax=max(0.6, float(np.nanmax(m.to_numpy()))))
    ax.set_xticks(range(len(labels)), labels, rotation=45, ha="right")
    ax.set_yticks(range(len(exprs)), exprs)
    ax.set_xlabel("label rated")
    ax.set_ylabel("expression shown")
    for i in range(len(exprs)):
        for j in range(len(labels)):
            v = m.iat[i, j]
            ax.text(
                j,
                i,
                f"{v:.2f}",
                ha="center",
                va="center",
                fontsize=7,
                color="white" if v > 0.4 else "black",
                fontweight="bold" if exprs[i] == labels[j] else None,
            )
    ax.figure.colorbar(im, ax=ax, shrink=0.8, label="mean rating (0–1)")
    ax.set_title("Expression × label: mean ratings (conditions 1–3)", loc="left", fontsize=10)
    return ax


#: Report figures: file stem → (function, caption). fig7 is a Figure, the rest Axes.
REPORT_FIGURES = {
    "fig2-distance-intensity": (
        fig2_distance_intensity,
        "Fig. 2: distance × intensity on perceived sadness (all expressions).",
    ),
    "fig3-target-low-high": (fig3_target_low_high, "Fig. 3: target intensity at low and high intensity, 95% CIs."),
    "fig4-anger-low-high": (
        fig4_label_low_high,
        "Fig. 4: perceived anger in every expression, low and high intensity.",
    ),
    "fig5-naturalness": (fig5_naturalness, "Fig. 5: perceived naturalness per expression."),
    "fig6-target-average": (fig6_target_average, "Fig. 6: target and average intensity per expression."),
    "fig7-profiles": (fig7_profiles, "Fig. 7a–j: the rating profile of each expression."),
    "fig8-frustration": (fig8_frustration, "Fig. 8: perceived frustration in every expression."),
    "fig9-nrshows": (fig9_nrshows, "Fig. 9: objective difficulty (nrShows) per expression."),
    "fig10-evil": (fig10_evil, "Fig. 10: perceived evil in every expression."),
    "confusion": (confusion_heatmap, "Expression × label confusion heatmap (mean ratings)."),
}


def save_all(cells: pd.DataFrame, out_dir, progress=None) -> dict[str, str]:
    """Draw every report figure into ``out_dir`` as PNG. Returns stem → file name."""
    from pathlib import Path

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {}
    for stem, (fn, _cap) in REPORT_FIGURES.items():
        res = fn(cells)
        fig = res if isinstance(res, matplotlib.figure.Figure) else res.figure
        name = f"{stem}.png"
        fig.savefig(out / name, dpi=120)
        plt.close(fig)
        files[stem] = name
        if progress:
            progress(f"figure {name}")
    return files

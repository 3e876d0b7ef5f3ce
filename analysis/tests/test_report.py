"""The report command end to end on the committed fixture, and the paper's values beside ours."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib.axes
import matplotlib.figure
import pytest

from emoface_analysis import figures as F
from emoface_analysis.cli import main
from emoface_analysis.paper import paper_values
from emoface_analysis.registry import stats_keys

FIXTURE = Path(__file__).parent / "fixtures" / "sim19-export.json"


@pytest.fixture(scope="module")
def report(report_run):
    return report_run[0]


def test_report_files(report):
    for name in ("report.md", "report.html", "stats.json", "trials.csv", "trials-long.csv"):
        assert (report / name).stat().st_size > 0, name
    for stem in F.REPORT_FIGURES:
        png = report / f"{stem}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", stem
    html = (report / "report.html").read_text()
    assert '<img src="fig3-target-low-high.png"' in html
    md = (report / "report.md").read_text()
    for section in ("Table 2.", "Table 3.", "Table 4.", "Multivariate tests", "Correlation"):
        assert section in md


def test_stats_json_keys(report):
    s = json.loads((report / "stats.json").read_text())
    assert s["schema"] == "emoface-analysis-stats/1"
    assert s["n_participants"] == 19 and s["n_trials"] == 1140
    for k in stats_keys():
        assert k in s, k
    assert len(s["table2"]) == 10 and len(s["table3"]) == 14 and len(s["table4"]) == 10
    assert len(s["expression_pairwise"]) == 3 * 45 and len(s["uniqueness"]) == 90
    assert {r["effect"] for r in s["multivariate"]} == {
        "morphology",
        "view",
        "distance",
        "intensity",
        "distance:intensity",
    }
    assert set(s["correlation"]) >= {"r", "n", "p", "paper_r", "paper_n", "paper_p"}
    assert s["directions"]["intensity"] == {"a": "low", "b": "high", "a_conditions": [4, 5], "b_conditions": [1, 2]}
    t3 = {r["outcome"]: r for r in s["table3"]}
    assert set(t3["nrShows"]) >= {"df", "error_df", "F", "p", "eps", "paper_df", "paper_error_df", "paper_F", "paper_p"}


def test_paper_values_beside_ours(report):
    s = json.loads((report / "stats.json").read_text())
    t3 = {r["outcome"]: r for r in s["table3"]}
    # Table 3 as printed: nrShows 4.654, 83.77017, 1.554, 0.186
    assert (
        t3["nrShows"]["paper_df"],
        t3["nrShows"]["paper_error_df"],
        t3["nrShows"]["paper_F"],
        t3["nrShows"]["paper_p"],
    ) == (4.654, 83.77017, 1.554, 0.186)
    t2 = {r["expression"]: r for r in s["table2"]}
    assert (t2["furious"]["paper_low"], t2["furious"]["paper_high"], t2["furious"]["paper_t"]) == (0.05, 0.32, -3.47)
    t4 = {r["expression"]: r for r in s["table4"]}
    assert (t4["sad"]["paper_average"], t4["sad"]["paper_target"], t4["sad"]["paper_quality"]) == (0.069, 0.588, 0.848)
    mv = {r["effect"]: r for r in s["multivariate"]}
    assert mv["view"]["paper_F"] == 13.2 and mv["view"]["paper_p"] == "<0.01"
    assert mv["distance:intensity"]["paper_F"] == 0.98
    it = {(r["effect"], r["outcome"]): r for r in s["interactions"]}
    assert it[("view:expression", "sad")]["paper_df1_gg"] == 3.42
    assert it[("intensity:expression", "naturalness")]["paper_df2_gg"] == 93.9
    me = {(r["effect"], r["outcome"]): r for r in s["factorial_effects"]}
    assert me[("intensity", "target_intensity")]["paper_F"] == 92.6
    assert me[("distance:intensity", "sad")]["paper_F"] == 6.75
    pt = {(r["effect"], r["expression"], r["outcome"]): r for r in s["paired_tests"]}
    assert pt[("morphology", "furious", "naturalness")]["paper_t"] == -5.1
    assert s["correlation"]["paper_r"] == 0.5


def test_paper_values_file_is_complete():
    pv = paper_values()
    assert len(pv["table2"]) == 10 and len(pv["table3"]) == 14 and len(pv["table4"]) == 10
    for e, r in pv["table4"].items():  # quality = target / (average * 10), to the paper's rounding
        assert r["quality"] == pytest.approx(r["target"] / (r["average"] * 10), abs=0.01), e
    for r in pv["table3"].values():  # error df = df * (n - 1)
        assert r["error_df"] == pytest.approx(r["df"] * 18, rel=2e-3)
    assert set(pv["multivariate"]) == {"morphology", "view", "distance", "intensity", "distance:intensity"}


def test_progress_on_stderr(report_run):
    _, out, err = report_run
    assert "read " in err and "Hotelling" in err and "figure fig2-distance-intensity.png" in err
    assert "report.html" in out and "Hotelling" not in out


def test_bad_input_exit_code(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"schemaVersion": "emoface-results/1"}')
    assert main(["report", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "bad.json: $: 'emofaceVersion' is a required property" in err


@pytest.mark.parametrize(
    "fn",
    [
        F.fig2_distance_intensity,
        F.fig4_label_low_high,
        F.fig3_target_low_high,
        F.fig5_naturalness,
        F.fig6_target_average,
        F.fig8_frustration,
        F.fig9_nrshows,
        F.fig10_evil,
        F.confusion_heatmap,
    ],
)
def test_figures_return_axes_and_accept_ax(fn, fixture_cells):
    import matplotlib.pyplot as plt

    cells, _ = fixture_cells
    ax = fn(cells)
    assert isinstance(ax, matplotlib.axes.Axes)
    fig, given = plt.subplots()
    assert fn(cells, ax=given) is given
    plt.close("all")


def test_fig7(fixture_cells):
    import matplotlib.pyplot as plt

    cells, _ = fixture_cells
    ax = F.fig7_profile(cells, "evil")
    red = [p for p in ax.patches if p.get_facecolor()[:3] == matplotlib.colors.to_rgb(F.RED)]
    assert len(red) == 1  # the target label
    assert isinstance(F.fig7_profiles(cells), matplotlib.figure.Figure)
    plt.close("all")


def test_mean_ci():
    m, h = F.mean_ci([1.0, 2.0, 3.0])
    assert m == 2.0
    assert h == pytest.approx(2.4841377, rel=1e-6)  # R: t.test(c(1,2,3))$conf.int -> 2 ± 2.484138


def test_analyze_script_runs_the_cli():
    """analysis/analyze.sh, what `npm run analyze -- …` calls (it reuses the existing venv)."""
    import subprocess

    script = Path(__file__).parents[1] / "analyze.sh"
    r = subprocess.run(
        ["bash", str(script), "power", "--test", "paired-t", "--d", "0.8", "--json"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["n"] == 15


def test_agreement_with_the_paper(report):
    from emoface_analysis.paper import paper_significant

    assert [paper_significant(p) for p in ("ns", "<0.05", "<0.02", "<0.001", 0.05, 0.08, None)] == [
        False,
        True,
        True,
        True,
        True,
        False,
        None,
    ]
    s = json.loads((report / "stats.json").read_text())
    mv = {r["effect"]: r for r in s["multivariate"]}
    assert mv["intensity"]["agrees"] is True  # ours p < .001, the paper's p < .02
    assert mv["morphology"]["agrees"] is True  # both not significant
    t3 = {r["outcome"]: r for r in s["table3"]}
    assert t3["naturalness"]["agrees"] is False  # the fixture plants no naturalness effect; the paper found one
    assert s["table4"][0].get("agrees") is None  # Table 4 has no p
    assert "results for which the paper gives a p value" in (report / "report.md").read_text()


def test_report_survives_a_constant_outcome(tmp_path):
    """Nobody replays (nrShows always 1): its tests are NaN/null, Hotelling drops it, the rest runs."""
    from emoface_analysis.io import validate_document
    from emoface_analysis.report import write_report
    from emoface_analysis.simulate import Effects, simulate_study
    from emoface_analysis.tidy import trials_frame

    docs = simulate_study(15, Effects(intensity=0.3, replays=0.0), seed=3, detail=False)
    trials, design = trials_frame([validate_document(d, f"c{i}.json") for i, d in enumerate(docs)])
    write_report(trials, design, tmp_path)
    s = json.loads((tmp_path / "stats.json").read_text())
    mv = {r["effect"]: r for r in s["multivariate"]}
    assert mv["intensity"]["dropped"] == "nrShows" and mv["intensity"]["df1"] == 12
    assert mv["intensity"]["p"] < 0.05
    t3 = {r["outcome"]: r for r in s["table3"]}
    assert t3["nrShows"]["F"] is None and t3["joy"]["F"] > 0

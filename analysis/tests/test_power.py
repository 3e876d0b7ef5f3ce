"""Sample-size planning (noncentral t and F)."""

from __future__ import annotations

import json

import pytest
from scipy import stats

from emoface_analysis import power as P
from emoface_analysis.cli import main


def test_paired_t_n_known_values():
    # G*Power 3.1, t tests, matched pairs, two tails, alpha .05, power .8: dz 0.5 -> 34, dz 0.8 -> 15
    assert P.paired_t_n(0.5) == 34
    assert P.paired_t_n(0.8) == 15
    assert P.paired_t_power(0.5, 34) >= 0.8 > P.paired_t_power(0.5, 33)


def test_hotelling_with_one_outcome_is_the_squared_t():
    # with p = 1, Hotelling's F(1, n-1) is t^2 and the noncentrality n D^2 is (d sqrt n)^2:
    # its power equals the two-sided paired t's
    for n in (10, 20, 40):
        assert P.hotelling_power(0.25, n, p=1) == pytest.approx(P.paired_t_power(0.5, n), rel=1e-6)


def test_hotelling_n_monotone_and_minimal():
    n = P.hotelling_n(1.0, p=13)
    assert P.hotelling_power(1.0, n, 13) >= 0.8 > P.hotelling_power(1.0, n - 1, 13)
    assert P.hotelling_n(2.0) < n < P.hotelling_n(0.5)
    # the noncentral F against scipy directly
    fc = stats.f.ppf(0.95, 13, n - 13)
    assert stats.ncf.sf(fc, 13, n - 13, n * 1.0) == pytest.approx(P.hotelling_power(1.0, n))


def test_rm_anova_n():
    assert P.rm_anova_n(0.1, levels=10, epsilon=0.5) > P.rm_anova_n(0.1, levels=10, epsilon=1.0)


def test_errors():
    with pytest.raises(ValueError, match="power must be"):
        P.paired_t_n(0.5, power=1.5)
    with pytest.raises(ValueError, match="d must not be 0"):
        P.paired_t_n(0)


def test_power_cli(capsys):
    assert main(["power", "--test", "paired-t", "--d", "0.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["n"] == 34 and out["alpha"] == 0.05 and out["power"] == 0.8
    assert main(["power", "--test", "hotelling", "--D2", "1.0"]) == 0
    assert "31 participants" in capsys.readouterr().out


def test_observed_effects(fixture_results):
    obs = P.observed_effects(fixture_results)
    mv = fixture_results["multivariate"].set_index("effect")
    # unbiased D² = T² (n − p − 2) / (n (n − 1)) − p / n, truncated at 0
    t2i = mv.loc["intensity", "T2"]
    assert obs["multivariate_D2"]["intensity"] == pytest.approx(t2i * 4 / (19 * 18) - 13 / 19)
    assert obs["multivariate_D2"]["morphology"] == 0.0  # no morphology effect planted in the fixture
    t2 = fixture_results["table2"].set_index("expression")
    assert obs["table2_dz"]["afraid"] == pytest.approx(t2.loc["afraid", "t"] / 19**0.5 * (1 - 3 / 71))
    # a strong observed effect needs fewer participants than the study had
    assert P.hotelling_n(obs["multivariate_D2"]["intensity"]) < 19


def test_unbiased_D2_is_unbiased():
    """Simulated one-sample T² with known D²: the correction's mean is close to the truth, the
    plain T² / n far above it."""
    import numpy as np

    rng = np.random.default_rng(1)
    n, p, delta = 19, 13, 0.3  # D² = p * delta² = 1.17
    est, plain = [], []
    for _ in range(2000):
        x = rng.standard_normal((n, p)) + delta
        m, s = x.mean(0), np.cov(x, rowvar=False)
        t2 = n * m @ np.linalg.solve(s, m)
        est.append(t2 * (n - p - 2) / (n * (n - 1)) - p / n)
        plain.append(t2 / n)
    assert np.mean(est) == pytest.approx(p * delta**2, rel=0.1)
    assert np.mean(plain) > 3 * p * delta**2
    assert P.unbiased_D2(100.0, 19, 13) == pytest.approx(max(0.0, 100 * 4 / 342 - 13 / 19))

"""The paper's analyses (Broekens, Qu & Brinkman, section 3), one function per analysis.

The modules: :mod:`.factors` (factors, cell means), :mod:`.multivariate`, :mod:`.univariate`,
:mod:`.tables`; this module re-exports their public functions.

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

from .factors import (  # noqa: F401  (helpers re-exported for tests and advanced use)
    DI_CELLS,
    FACTORS,
    PROFILE_CONDITIONS,
    Factor,
    _level_means,
    _pair,
    _paired,
    _profile_means,
    cell_means,
    check_paper_design,
)
from .multivariate import hotelling_one_sample, multivariate_tests
from .tables import (
    PAIRWISE_OUTCOMES,
    correlation,
    expression_pairwise,
    table2,
    table3,
    table4,
    uniqueness,
)
from .univariate import (
    expression_interactions,
    factorial_effects,
    main_effects,
    paired_tests,
)

__all__ = [
    "FACTORS",
    "Factor",
    "PROFILE_CONDITIONS",
    "PAIRWISE_OUTCOMES",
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
]

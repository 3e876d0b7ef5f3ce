"""emoface-analysis: the statistics, tables and figures of Broekens, Qu & Brinkman (section 3)
from emoface results JSON.

Typical use::

    from emoface_analysis import load_inputs, trials_frame, cell_means, table3
    docs = load_inputs(["data/results/"])
    trials, design = trials_frame(docs)
    cells = cell_means(trials, design)
    table3(cells, design)
"""

from .analyses import (
    FACTORS,
    cell_means,
    correlation,
    expression_interactions,
    factorial_effects,
    main_effects,
    multivariate_tests,
    paired_tests,
    table2,
    table3,
    table4,
    uniqueness,
)
from .io import InputError, load_inputs, validate_document
from .simulate import Effects, simulate_study
from .tidy import long_frame, trials_frame

__version__ = "0.1.0"

__all__ = [
    "FACTORS",
    "Effects",
    "InputError",
    "cell_means",
    "correlation",
    "expression_interactions",
    "factorial_effects",
    "load_inputs",
    "long_frame",
    "main_effects",
    "multivariate_tests",
    "paired_tests",
    "simulate_study",
    "table2",
    "table3",
    "table4",
    "trials_frame",
    "uniqueness",
    "validate_document",
]

"""The compiled yes/no schema check agrees with jsonschema, value for value.

:mod:`emoface_analysis.schema_check` lets a document through without jsonschema when it says
"valid", so it must never accept what jsonschema rejects. These tests compare the two on the
repository's schemas: every type, and a few thousand seeded mutations of valid documents (a
results document, an export and a protocol), each either a changed value, a removed or an added
key, or a changed list.
"""

from __future__ import annotations

import copy
import json
import random

import pytest
from jsonschema import Draft202012Validator

from emoface_analysis import io
from emoface_analysis.schema_check import TYPES, Unsupported, compile_schemas
from emoface_analysis.simulate import simulate_study

DIRECTORY = str(io.schema_dir())
VALIDATORS = io._validators(DIRECTORY)
CHECKS = compile_schemas(io._schemas(DIRECTORY), io._FORMATS)

VALUES = [
    None, True, False, 0, 1, -1, 1.0, 1.5, -0.5, 11, 12, 64, 101, 10**12, float("nan"), "", "x", "joy",
    "A", "x" * 65, "x" * 101, "2026-01-01T00:00:00.000Z", "2026-13-01T00:00:00Z", "yesterday",
    "frontal", "lateral", "broekens2010", "emoface-results/1", [], [1], ["joy"], [{}], {}, {"a": 1},
]


def test_the_repository_schemas_compile():
    # Were one to use a keyword the compiler lacks, io would fall back to jsonschema alone and the
    # n = 1000 report would take 100 s again; this says so.
    assert sorted(CHECKS) == sorted(io.SCHEMA_NAMES)
    assert sorted(io._fast_checks(DIRECTORY)) == sorted(io.SCHEMA_NAMES)


def test_types_are_jsonschemas():
    import numpy as np

    checker = Draft202012Validator.TYPE_CHECKER
    for v in VALUES + [np.float64(2.0), np.int64(3), np.float64(2.5), 2**70, -0.0]:
        for name, is_type in TYPES.items():
            assert is_type(v) == checker.is_type(v, name), (v, name)


def test_unknown_keywords_are_not_compiled():
    base = {"$id": "https://example.org/s.json"}
    for extra in ({"patternProperties": {"^a": {}}}, {"prefixItems": [{}]}, {"anyOf": [{}]},
                  {"properties": {"a": {"$id": "x"}}}, {"type": "float"}):
        with pytest.raises(Unsupported):
            compile_schemas({"s.json": {**base, **extra}}, io._FORMATS)


def _paths(doc, prefix=()):
    """Every (container, key) of a JSON document, depth first."""
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield doc, k
            yield from _paths(v)
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield doc, i
            yield from _paths(v)


def _mutate(doc, rng: random.Random):
    d = copy.deepcopy(doc)
    places = list(_paths(d))
    container, key = rng.choice(places)
    r = rng.random()
    if r < 0.6:
        container[key] = copy.deepcopy(rng.choice(VALUES))
    elif r < 0.75 and isinstance(container, dict):
        del container[key]
    elif r < 0.85 and isinstance(container, dict):
        container[rng.choice(["extra", "joy", "id", "x" * 70])] = copy.deepcopy(rng.choice(VALUES))
    elif isinstance(container[key], list):
        lst = container[key]
        if lst and rng.random() < 0.5:
            lst.append(copy.deepcopy(lst[0]))
        else:
            lst.clear()
    elif isinstance(container[key], (int, float)) and not isinstance(container[key], bool):
        container[key] = container[key] + rng.choice([-1000, -1, -0.5, 0.5, 1, 1000])
    else:
        container[key] = copy.deepcopy(rng.choice(VALUES))
    return d


def _small_results_document():
    d = simulate_study(1, seed=11)[0]
    d = json.loads(json.dumps(d))
    d["trials"] = d["trials"][:2] + d["trials"][-2:]  # practice and rated trials; validation cost ∝ trials
    return d


@pytest.mark.parametrize(
    "name, make, count",
    [
        ("results.schema.json", _small_results_document, 600),
        ("protocol.schema.json", io.load_default_protocol, 400),
        (
            "results-export.schema.json",
            lambda: {
                "schemaVersion": io.EXPORT_VERSION,
                "exportedAt": "2026-01-02T00:00:00.000Z",
                "results": [_small_results_document()],
            },
            150,
        ),
    ],
)
def test_agrees_with_jsonschema_on_mutated_documents(name, make, count):
    doc = make()
    validator = VALIDATORS[name]
    check = CHECKS[name]
    assert validator.is_valid(doc), list(validator.iter_errors(doc))[:1]
    assert check(doc)
    rng = random.Random(f"{name}-2026")
    verdicts = {True: 0, False: 0}
    for i in range(count):
        m = _mutate(doc, rng)
        want = validator.is_valid(m)
        assert check(m) == want, (i, next(iter(validator.iter_errors(m)), None))
        verdicts[want] += 1
    # The mutations reach both sides: most break the document, some keep it valid.
    assert verdicts[False] > count // 3 and verdicts[True] > count // 20, verdicts

"""A fast yes/no check of a document against the shared JSON Schemas, compiled from the same files.

``jsonschema`` walks the schema anew for every value (a new validator object per subschema), about
90 ms per results document of 61 trials: 90 s of the 107 s report on 1,000 participants. This module
compiles a schema once into nested Python closures that answer only *is it valid?* (no messages).
:mod:`emoface_analysis.io` asks it first and runs ``jsonschema`` only when it says no, so every
error message is still ``jsonschema``'s, and a document is accepted only when both agree it is
valid (the closures accept nothing that ``jsonschema`` rejects; ``tests/test_schema_check.py``
checks that on thousands of mutated documents).

Only the keywords of the emoface schemas are compiled, with ``jsonschema``'s own type checker,
equality, uniqueness and format checker. A schema using any other keyword (or a nested ``$id``)
raises :class:`Unsupported`, and the caller uses ``jsonschema`` alone.
"""

from __future__ import annotations

import numbers
import re
from typing import Any, Callable, Mapping
from urllib.parse import urldefrag

from jsonschema import FormatChecker
from jsonschema._utils import equal, uniq

__all__ = ["TYPES", "Unsupported", "compile_schemas"]

Check = Callable[[Any], bool]

# Keywords that only annotate: they never make a value invalid.
_ANNOTATIONS = frozenset(
    {"$schema", "$id", "$defs", "$comment", "title", "description", "default", "examples", "deprecated",
     "readOnly", "writeOnly"}
)


def _is_integer(x: Any) -> bool:
    return (isinstance(x, int) and not isinstance(x, bool)) or (isinstance(x, float) and x.is_integer())


def _is_number(x: Any) -> bool:
    t = type(x)
    if t is int or t is float:
        return True
    return isinstance(x, numbers.Number) and not isinstance(x, bool)


# Draft 2020-12's types as jsonschema's type checker defines them (1.0 is an integer, True is not a
# number); tests/test_schema_check.py compares them with Draft202012Validator.TYPE_CHECKER.
TYPES: dict[str, Check] = {
    "null": lambda x: x is None,
    "boolean": lambda x: isinstance(x, bool),
    "integer": _is_integer,
    "number": _is_number,
    "string": lambda x: isinstance(x, str),
    "array": lambda x: isinstance(x, list),
    "object": lambda x: isinstance(x, dict),
}


class Unsupported(ValueError):
    """The schema uses a keyword this compiler does not know; validate with jsonschema alone."""


def _pointer(doc: Any, fragment: str) -> Any:
    if fragment in ("", "/"):
        return doc
    if not fragment.startswith("/"):
        raise Unsupported(f"$ref fragment {fragment!r} is not a JSON pointer")
    for part in fragment[1:].split("/"):
        part = part.replace("~1", "/").replace("~0", "~")
        doc = doc[int(part)] if isinstance(doc, list) else doc[part]
    return doc


def compile_schemas(schemas: Mapping[str, dict[str, Any]], format_checker: FormatChecker) -> dict[str, Check]:
    """Compile every schema of a set that refer to each other by file name or ``$id``.

    Parameters
    ----------
    schemas : mapping of str to dict
        File name → parsed schema (each with a root ``$id``).
    format_checker : FormatChecker
        The one ``jsonschema`` uses, so ``format`` means the same.

    Returns
    -------
    dict of str to callable
        File name → ``check(instance) -> bool``.

    Raises
    ------
    Unsupported
        When a schema uses a keyword not compiled here.
    """
    by_uri: dict[str, dict[str, Any]] = {}
    for name, s in schemas.items():
        by_uri[name] = s
        by_uri[s["$id"]] = s
        by_uri[urldefrag(s["$id"])[0].rsplit("/", 1)[-1]] = s
    base_of = {id(s): name for name, s in schemas.items()}
    compiled: dict[tuple[int, str], Check] = {}

    def ref(base: dict[str, Any], target: str) -> Check:
        uri, fragment = urldefrag(target)
        if uri:
            doc = by_uri.get(uri) or by_uri.get(uri.rsplit("/", 1)[-1])
            if doc is None:
                raise Unsupported(f"$ref {target!r} names no known schema")
        else:
            doc = base
        key = (id(doc), fragment)
        if key not in compiled:
            # Bound late, so recursive schemas compile.
            slot: list[Check] = []
            compiled[key] = lambda x: slot[0](x)
            slot.append(node(doc, _pointer(doc, fragment)))
        return compiled[key]

    def node(base: dict[str, Any], s: Any) -> Check:
        if s is True:
            return lambda x: True
        if s is False:
            return lambda x: False
        if not isinstance(s, dict):
            raise Unsupported(f"schema {s!r} is neither an object nor a boolean")
        if "$id" in s and id(s) not in base_of:
            raise Unsupported("a nested $id")
        checks: list[Check] = []
        add = checks.append
        for k, v in s.items():
            if k in _ANNOTATIONS or k in ("properties", "additionalProperties", "then", "else"):
                continue
            if k == "type":
                names = [v] if isinstance(v, str) else list(v)
                if any(t not in TYPES for t in names):
                    raise Unsupported(f"type {v!r}")
                if len(names) == 1:
                    add(TYPES[names[0]])
                else:
                    add(lambda x, ts=tuple(TYPES[t] for t in names): any(t(x) for t in ts))
            elif k == "enum":
                add(lambda x, e=v: any(equal(each, x) for each in e))
            elif k == "const":
                add(lambda x, c=v: equal(c, x))
            elif k == "required":
                add(lambda x, r=v: not isinstance(x, dict) or all(p in x for p in r))
            # The comparisons are jsonschema's, negated (so NaN passes them, as it does there).
            elif k == "minimum":
                add(lambda x, b=v: not _is_number(x) or not x < b)
            elif k == "maximum":
                add(lambda x, b=v: not _is_number(x) or not x > b)
            elif k == "exclusiveMinimum":
                add(lambda x, b=v: not _is_number(x) or not x <= b)
            elif k == "exclusiveMaximum":
                add(lambda x, b=v: not _is_number(x) or not x >= b)
            elif k in ("minLength", "maxLength"):
                ok = (lambda n, b: not n < b) if k == "minLength" else (lambda n, b: not n > b)
                add(lambda x, b=v, ok=ok: not isinstance(x, str) or ok(len(x), b))
            elif k == "pattern":
                add(lambda x, p=v: not isinstance(x, str) or re.search(p, x) is not None)
            elif k == "format":
                add(lambda x, f=v: format_checker.conforms(x, f))
            elif k in ("minItems", "maxItems"):
                ok = (lambda n, b: not n < b) if k == "minItems" else (lambda n, b: not n > b)
                add(lambda x, b=v, ok=ok: not isinstance(x, list) or ok(len(x), b))
            elif k == "uniqueItems":
                if v:
                    add(lambda x: not isinstance(x, list) or uniq(x))
            elif k == "items":
                item = node(base, v)
                add(_each(item))
            elif k in ("minProperties", "maxProperties"):
                ok = (lambda n, b: not n < b) if k == "minProperties" else (lambda n, b: not n > b)
                add(lambda x, b=v, ok=ok: not isinstance(x, dict) or ok(len(x), b))
            elif k == "propertyNames":
                name = node(base, v)
                add(lambda x, c=name: not isinstance(x, dict) or all(c(p) for p in x))
            elif k == "$ref":
                add(ref(base, v))
            elif k == "if":
                # if / then / else: `then` applies where `if` holds, `else` where it does not.
                cond = node(base, v)
                then = node(base, s["then"]) if "then" in s else None
                other = node(base, s["else"]) if "else" in s else None
                add(
                    lambda x, c=cond, t=then, e=other: (t is None or t(x)) if c(x) else (e is None or e(x))
                )
            else:
                raise Unsupported(f"keyword {k!r}")
        if "properties" in s or "additionalProperties" in s:
            add(_object(base, s, node))
        if not checks:
            return lambda x: True
        if len(checks) == 1:
            return checks[0]
        return _all_of(tuple(checks))

    return {name: node(s, s) for name, s in schemas.items()}


def _each(item: Check) -> Check:
    def check(x: Any) -> bool:
        if isinstance(x, list):
            for i in x:
                if not item(i):
                    return False
        return True

    return check


def _all_of(checks: tuple[Check, ...]) -> Check:
    def check(x: Any) -> bool:
        for c in checks:
            if not c(x):
                return False
        return True

    return check


def _object(base: dict[str, Any], s: dict[str, Any], node: Callable[[dict[str, Any], Any], Check]) -> Check:
    """``properties`` and ``additionalProperties`` of one schema object (objects only)."""
    props = {p: node(base, sub) for p, sub in s.get("properties", {}).items()}
    extra = s.get("additionalProperties", True)
    more = None if extra is True or extra is False else node(base, extra)
    closed = extra is False
    items = tuple(props.items())

    def check(x: Any) -> bool:
        if not isinstance(x, dict):
            return True
        for p, v in x.items():
            c = props.get(p)
            if c is None:
                if closed or (more is not None and not more(v)):
                    return False
        for p, c in items:
            if p in x and not c(x[p]):
                return False
        return True

    return check

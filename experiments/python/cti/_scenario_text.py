"""A scenario given as Python values, written as the YAML text the scenario reader takes.

The dict goes through the same reader, checks and messages as a scenario file: nothing about
the schema is repeated here. Every value is written in YAML flow style: strings double-quoted
(JSON's escapes are YAML's), floats by repr (which reads back as the same double), NaN and
infinities as YAML spells them so that the reader rejects them by name.
"""
from __future__ import annotations

import json
import math
from collections.abc import Mapping
from numbers import Integral, Real

import numpy as np


def yaml_text(value: object, path: str = "") -> str:
    """`value` as YAML flow text; `path` names the entry in a TypeError."""
    if isinstance(value, np.generic):
        value = value.item()
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, Integral):
        return str(int(value))
    if isinstance(value, Real):
        x = float(value)
        if math.isnan(x):
            return ".nan"
        if math.isinf(x):
            return ".inf" if x > 0 else "-.inf"
        return repr(x)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, Mapping):
        items = []
        for key, item in value.items():
            if not isinstance(key, str):
                raise TypeError(f"{path or 'scenario'}: keys must be strings, got {key!r}")
            items.append(f"{json.dumps(key, ensure_ascii=False)}: {yaml_text(item, _join(path, key))}")
        return "{" + ", ".join(items) + "}"
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(yaml_text(v, f"{path}[{i}]") for i, v in enumerate(value)) + "]"
    raise TypeError(f"{path or 'scenario'}: cannot write a {type(value).__name__} into a scenario")


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key

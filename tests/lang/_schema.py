"""A tiny JSON Schema validator for the subset docs/ir.schema.json uses
($ref, type, properties, required, additionalProperties: false, items, minItems,
enum, const, pattern, anyOf, minimum). No dependency on jsonschema."""

from __future__ import annotations

import re
from typing import Any

_TYPES = {
    "object": dict, "array": list, "string": str, "boolean": bool, "null": type(None),
}


def errors(value: Any, schema: dict[str, Any], root: dict[str, Any], path: str = "$") -> list[str]:
    """Every violation of ``schema`` by ``value`` (empty list when valid)."""
    if "$ref" in schema:
        name = schema["$ref"].removeprefix("#/$defs/")
        return errors(value, root["$defs"][name], root, path)
    out: list[str] = []
    t = schema.get("type")
    if t == "integer":
        if not isinstance(value, int) or isinstance(value, bool):
            return [f"{path}: expected integer, got {value!r}"]
    elif t == "number":
        if not isinstance(value, int | float) or isinstance(value, bool):
            return [f"{path}: expected number, got {value!r}"]
    elif t is not None and not isinstance(value, _TYPES[t]):
        return [f"{path}: expected {t}, got {type(value).__name__}"]
    if "const" in schema and value != schema["const"]:
        return [f"{path}: expected {schema['const']!r}, got {value!r}"]
    if "enum" in schema and value not in schema["enum"]:
        return [f"{path}: {value!r} not in {schema['enum']}"]
    if "pattern" in schema and not re.search(schema["pattern"], value):
        out.append(f"{path}: {value!r} does not match {schema['pattern']}")
    if "minimum" in schema and value < schema["minimum"]:
        out.append(f"{path}: {value} < {schema['minimum']}")
    if "anyOf" in schema:
        alts = [errors(value, s, root, path) for s in schema["anyOf"]]
        if all(alts):
            kind = value.get("kind") if isinstance(value, dict) else None
            best = min(alts, key=len)
            out.append(f"{path}: matches no alternative (kind={kind!r}); closest: {best[:3]}")
    if isinstance(value, dict):
        props = schema.get("properties", {})
        for key in schema.get("required", []):
            if key not in value:
                out.append(f"{path}: missing {key!r}")
        for key, v in value.items():
            if key in props:
                out.extend(errors(v, props[key], root, f"{path}.{key}"))
            elif schema.get("additionalProperties") is False:
                out.append(f"{path}: unexpected key {key!r}")
    if isinstance(value, list):
        if len(value) < schema.get("minItems", 0):
            out.append(f"{path}: fewer than {schema['minItems']} items")
        if "items" in schema:
            for i, v in enumerate(value):
                out.extend(errors(v, schema["items"], root, f"{path}[{i}]"))
    return out

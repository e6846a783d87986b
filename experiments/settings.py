"""The library's settings from a config node: a dataclass of ``rskills`` built field by field from the node's keys of
the same names, so that a runner does not copy them one by one (the schema's defaults are the dataclass's own,
:mod:`experiments.schema`)."""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Collection
from typing import Any, TypeVar

from omegaconf import DictConfig, ListConfig

T = TypeVar("T")

SCHEMA_KEYS = ("kind", "description")
"""Keys of an experiment node that say which runner it is for and what it shows, not how the library runs it."""


def build(cls: type[T], node: DictConfig, path: str, /, *, ignore: Collection[str] = SCHEMA_KEYS, **given: Any) -> T:
    """The dataclass ``cls``, each field ``given`` or else the value of ``node``'s key of its name.

    A list becomes a tuple where the field's default is one; a nested node becomes the field's dataclass (or that
    of an optional field, ``ViaPoint | None``), built the same way.

    Parameters
    ----------
    cls : dataclass type
    node : DictConfig
        A config node, e.g. ``cfg.experiment``.
    path : str
        Where ``node`` is in the config (``"experiment"``), for the errors.
    ignore : collection of str
        The node's keys that are none of ``cls``'s fields (default :data:`SCHEMA_KEYS`).
    **given
        Fields from elsewhere (another node, the run's seed, a library object).

    Raises
    ------
    ValueError
        If the node has a key that ``cls`` has no field for (neither given nor ignored), or ``cls`` has a field
        that is neither given nor in the node: the schema and the library disagree. The message names the key.
    """
    fields = {f.name: f for f in dataclasses.fields(cls)}
    keys = [str(key) for key in node.keys()]
    unknown = [key for key in keys if key not in fields and key not in given and key not in ignore]
    if unknown:
        raise ValueError(f"{path}.{unknown[0]}: {cls.__name__} has no field {unknown[0]!r} (its fields: "
                         f"{', '.join(fields)}); the schema and the library disagree")
    missing = [name for name in fields if name not in given and name not in keys]
    if missing:
        raise ValueError(f"{path}.{missing[0]}: missing, and {cls.__name__} needs it (not given either); the schema "
                         "and the library disagree")
    hints = typing.get_type_hints(cls)
    values = {name: given[name] if name in given else _value(node[name], fields[name], hints[name], f"{path}.{name}")
              for name in fields}
    return cls(**values)


def _value(value: Any, field: dataclasses.Field, hint: Any, path: str) -> Any:
    """A node's value as the field takes it: a list (a tuple if its default is one), a nested dataclass, or itself."""
    if isinstance(value, ListConfig):
        return tuple(value) if isinstance(field.default, tuple) else list(value)
    if isinstance(value, DictConfig):
        union = typing.get_origin(hint) in (typing.Union, types.UnionType)
        nested = [t for t in (typing.get_args(hint) if union else (hint,)) if dataclasses.is_dataclass(t)]
        if len(nested) != 1:
            raise ValueError(f"{path}: a config node, but the library's field is not one dataclass ({hint})")
        return build(nested[0], value, path, ignore=())
    return value

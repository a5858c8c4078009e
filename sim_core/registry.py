"""One registry through which scenario files find components by name.

A component is a class with a pydantic ``Params`` model whose ``kind`` field is a
``Literal`` naming it. Decorating the class with :func:`register` is all it takes to make it
available to scenario files, the JSON Schema and the CLI: adding a controller is one new
module in ``sim_core/controllers/`` (the package imports every module in it).
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType
from typing import Annotated, Any, Callable, TypeVar, Union

from pydantic import BaseModel, Field

ROLES = ("plant", "controller", "observer")
_REGISTRY: dict[str, dict[str, type]] = {role: {} for role in ROLES}

T = TypeVar("T", bound=type)


def register(role: str) -> Callable[[T], T]:
    """Class decorator: register a component under ``role`` by its ``Params.kind``."""
    if role not in _REGISTRY:
        raise ValueError(f"unknown component role {role!r}; expected one of {ROLES}")

    def deco(cls: T) -> T:
        kind = cls.Params.model_fields["kind"].default
        if kind in _REGISTRY[role]:
            raise ValueError(f"{role} kind {kind!r} registered twice")
        cls.kind = kind
        _REGISTRY[role][kind] = cls
        return cls

    return deco


def import_all(package: ModuleType) -> None:
    """Import every module of a component package so their ``@register`` runs."""
    for info in pkgutil.iter_modules(package.__path__):
        if not info.name.startswith("_"):
            importlib.import_module(f"{package.__name__}.{info.name}")


def component(role: str, kind: str) -> type:
    """The registered class for ``role``/``kind``."""
    try:
        return _REGISTRY[role][kind]
    except KeyError:
        raise KeyError(f"no {role} named {kind!r}; known: {sorted(_REGISTRY[role])}") from None


def kinds(role: str) -> list[str]:
    return sorted(_REGISTRY[role])


def components(role: str) -> dict[str, type]:
    return dict(_REGISTRY[role])


def params_union(role: str) -> Any:
    """Discriminated union of every registered ``Params`` model of ``role`` (on ``kind``)."""
    models = [cls.Params for cls in _REGISTRY[role].values()]
    if len(models) == 1:
        return models[0]
    return Annotated[Union[tuple(models)], Field(discriminator="kind")]


class ComponentParams(BaseModel):
    """Base of every component's parameter model: unknown fields are errors."""

    model_config = {"extra": "forbid"}

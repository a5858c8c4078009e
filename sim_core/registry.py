"""One registry through which scenario files find components by name.

A component is a class with a pydantic ``Params`` model whose ``kind`` field is a
``Literal`` naming it. Decorating the class with :func:`register` is all it takes to make it
available to scenario files, the JSON Schema and the CLI: adding a controller is one new
module in ``sim_core/controllers/`` (the package imports every module in it).

Other installed packages add components through the entry point group ``attlab.components``
(:data:`ENTRY_POINT_GROUP`): each entry point names a component class (registered under the
role of its base class, :data:`ROLES`) or a module whose import registers its classes.
:func:`load_plugins` loads them once, before the scenario model is built from the registry.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import warnings
from importlib import metadata
from types import ModuleType
from typing import Annotated, Any, Callable, TypeVar, Union

from pydantic import BaseModel, Field

ROLES = ("plant", "controller", "observer", "disturbance")
_REGISTRY: dict[str, dict[str, type]] = {role: {} for role in ROLES}
#: the entry point group through which installed packages add components
ENTRY_POINT_GROUP = "attlab.components"
_plugins_loaded = False
#: entry points loaded so far (name -> "module:attr"), and those that failed (name -> error)
plugins: dict[str, str] = {}
plugin_errors: dict[str, str] = {}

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


def role_of(cls: type) -> str:
    """The role of a component class: its ``role`` attribute, else that of its base class."""
    from sim_core.controllers._base import Controller
    from sim_core.disturbances.time_functions import DisturbanceTerm
    from sim_core.observers._base import Observer
    from sim_core.plants._base import Plant

    role = getattr(cls, "role", None)
    if role in ROLES:
        return role
    for base, name in ((Plant, "plant"), (Controller, "controller"), (Observer, "observer"),
                       (DisturbanceTerm, "disturbance")):
        if issubclass(cls, base):
            return name
    raise TypeError(f"{cls.__qualname__}: not a Plant, Controller, Observer or DisturbanceTerm subclass")


def load_plugins(group: str = ENTRY_POINT_GROUP) -> None:
    """Register the components of every installed package's ``attlab.components`` entry
    points (once). A class is registered under its role unless it already is (a module that
    decorates its classes with :func:`register` may be named instead). A plugin that fails
    to load is reported with a warning and in :data:`plugin_errors`; the rest still load."""
    global _plugins_loaded
    if _plugins_loaded:
        return
    _plugins_loaded = True
    for ep in sorted(metadata.entry_points(group=group), key=lambda e: e.name):
        try:
            obj = ep.load()
            if inspect.isclass(obj):
                role = role_of(obj)
                if _REGISTRY[role].get(getattr(obj.Params.model_fields["kind"], "default", None)) is not obj:
                    register(role)(obj)
            elif not inspect.ismodule(obj):
                raise TypeError(f"{ep.value}: expected a component class or a module")
            plugins[ep.name] = ep.value
        except Exception as e:  # a broken third-party package must not take the lab down
            plugin_errors[ep.name] = f"{type(e).__name__}: {e}"
            warnings.warn(f"component plugin {ep.name!r} ({ep.value}) not loaded: {e}", RuntimeWarning, stacklevel=2)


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
    """The registered kind names of ``role``, sorted."""
    return sorted(_REGISTRY[role])


def components(role: str) -> dict[str, type]:
    """The registered classes of ``role`` by kind."""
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

"""One registry of the leg's dynamics models, by name.

Analyses, the quadruped, the viewer and the command line look models up here::

    from leg_pin.dynamics import get_model
    model = get_model("pinocchio", params)       # params=None: the packaged leg
    result = model.inverse_dynamics(p, v, a, f_ground)
    result.tau, result.lengths, result.ldot

A new model registers a factory ``factory(params) -> DynamicsModel`` under its name with
:func:`register_model`; the built-in ones are registered by module path, so looking up
``"hand"`` never imports Pinocchio.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

from ..errors import DynamicsModelError
from ..model.params import LegParameters
from .base import DynamicsModel

#: A factory building a model for the given parameters (``None``: the packaged ones).
ModelFactory = Callable[[LegParameters | None], DynamicsModel]

#: Built-in models: name -> "module:factory" (imported on first use).
_BUILTIN: dict[str, str] = {
    "hand": "leg_pin.dynamics.hand:HandModel",
    "pinocchio": "leg_pin.dynamics.pinocchio:PinocchioModel",
    "mujoco": "leg_pin.dynamics.mujoco:MujocoModel",
}
_FACTORIES: dict[str, ModelFactory | str] = dict(_BUILTIN)
#: Models that simulate in time: their ``inverse_dynamics`` needs the sample instants ``t``.
_TIMED: set[str] = {"mujoco"}


def register_model(
    name: str, factory: ModelFactory | str, *, replace: bool = False, timed: bool = False
) -> None:
    """Register a dynamics model under ``name``.

    Args:
        name: Registry name (lower case, no spaces), e.g. ``"mujoco"``.
        factory: ``factory(params) -> DynamicsModel``, or ``"module:attribute"`` naming one
            (imported on first use).
        replace: Allow replacing an existing registration.
        timed: The model simulates in time (its ``inverse_dynamics`` needs ``t``), so analyses that
            evaluate it on quadrature nodes or scattered samples cannot use it.

    Raises:
        DynamicsModelError: A bad name, or the name is taken and ``replace`` is false.
    """
    if not isinstance(name, str) or not name or not name.isidentifier() or name != name.lower():
        raise DynamicsModelError(f"model name must be a lower-case identifier, got {name!r}")
    if name in _FACTORIES and not replace:
        raise DynamicsModelError(f"a dynamics model named {name!r} is already registered")
    if isinstance(factory, str):
        module, colon, attribute = factory.partition(":")
        if not (
            colon
            and all(part.isidentifier() for part in module.split("."))
            and attribute.isidentifier()
        ):
            raise DynamicsModelError(
                f"model factory must be 'package.module:attribute', got {factory!r}"
            )
    elif not callable(factory):
        raise DynamicsModelError(
            f"model factory must be callable or 'package.module:attribute', got {factory!r}"
        )
    _FACTORIES[name] = factory
    if timed:
        _TIMED.add(name)
    else:
        _TIMED.discard(name)


def available_models(*, timed: bool = True) -> tuple[str, ...]:
    """Names of the registered dynamics models, in registration order.

    Args:
        timed: Include the models that simulate in time (they need the sample instants ``t``);
            ``False`` lists only the algebraic models, usable on any set of samples.
    """
    return tuple(name for name in _FACTORIES if timed or name not in _TIMED)


def _resolve(name: str) -> ModelFactory:
    factory = _FACTORIES[name]
    if isinstance(factory, str):
        module, _, attribute = factory.partition(":")
        try:
            factory = getattr(importlib.import_module(module), attribute)
        except (ImportError, AttributeError, ValueError) as exc:
            raise DynamicsModelError(
                f"dynamics model {name!r}: cannot import its factory {_FACTORIES[name]!r}: {exc}"
            ) from exc
        _FACTORIES[name] = factory
    return factory


def get_model(name: str, params: LegParameters | None = None) -> DynamicsModel:
    """Build the dynamics model ``name`` for a leg.

    Args:
        name: A name of :func:`available_models` (``"hand"``, ``"pinocchio"``, ...).
        params: Leg parameters (``None``: the packaged ones).

    Returns:
        A fresh model; keep it to reuse its set-up (Pinocchio data, ...) over many calls.

    Raises:
        DynamicsModelError: Unknown model name.
    """
    if name not in _FACTORIES:
        raise DynamicsModelError(
            f"dynamics model must be one of {', '.join(available_models())}; got {name!r}"
        )
    return _resolve(name)(params)

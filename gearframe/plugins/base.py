"""Base classes of the four plugin groups and the parameter declaration.

A plugin is a class with a ``name``, a one-line ``description`` and a dict
``parameters`` of :class:`Param`. gearframe validates the parameters a model
file gives (units, ranges, choices) before it instantiates the class, so a
misused plugin fails at load time with an :class:`~gearframe.InputError`.
The class then receives plain SI floats (or ints, strings, arrays).

Groups (entry points):

``gearframe.elements``
    :class:`ElementType` — structural element types.
``gearframe.deviations``
    :class:`DeviationModel` — normal deviation e(M_i) on the cells of a mesh.
``gearframe.stiffness``
    :class:`StiffnessModel` — stiffness per unit contact length of the cells.
``gearframe.solvers``
    :class:`Solver` — solvers of a :class:`~gearframe.ParametricProblem`.
``gearframe.excitations``
    :class:`ExcitationModel` — external loads at a node (unbalance, torque ripple, force tables).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from ..errors import InputError, suggest
from ..units import parse_quantity


@dataclass(frozen=True)
class Param:
    """Declaration of one plugin parameter.

    ``kind`` is one of ``"quantity"`` (a float in ``unit``; dimensionless when
    ``unit`` is None), ``"int"``, ``"str"``, ``"bool"``, ``"quantity_list"``
    (a list of quantities in ``unit``) or ``"any"``.
    """

    unit: str | None = None
    default: Any = None
    doc: str = ""
    kind: str = "quantity"
    choices: tuple[str, ...] | None = None
    minimum: float | None = None
    maximum: float | None = None
    required: bool = False
    #: False for a parameter added after models were stored: at its default it stays out of
    #: ``Model.content_hash``, so existing hashes (sweep stores, provenance) stay valid
    hashed_at_default: bool = True

    def validate(self, value: Any, path: str) -> Any:
        if self.kind == "quantity":
            out = parse_quantity(value, self.unit, path)
            self._check_range(out, path)
            return out
        if self.kind == "quantity_list":
            if isinstance(value, (str, int, float)):
                value = [value]
            if not isinstance(value, (list, tuple)):
                raise InputError(f"expected a list of quantities in {self.unit}", path)
            out = np.array([parse_quantity(v, self.unit, f"{path}[{i}]") for i, v in enumerate(value)])
            for v in out:
                self._check_range(v, path)
            return out
        if self.kind == "int":
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise InputError(f"expected an integer, got {value!r}", path)
            self._check_range(value, path)
            return int(value)
        if self.kind == "bool":
            if not isinstance(value, bool):
                raise InputError(f"expected true or false, got {value!r}", path)
            return value
        if self.kind == "str":
            if not isinstance(value, str):
                raise InputError(f"expected a string, got {value!r}", path)
            if self.choices and value not in self.choices:
                raise InputError(f"invalid value {value!r}; {suggest(value, self.choices)}", path)
            return value
        return value

    def _check_range(self, v: float, path: str) -> None:
        if self.minimum is not None and v < self.minimum:
            raise InputError(f"must be >= {self.minimum} {self.unit or ''}".rstrip() + f", got {v:g}", path)
        if self.maximum is not None and v > self.maximum:
            raise InputError(f"must be <= {self.maximum} {self.unit or ''}".rstrip() + f", got {v:g}", path)


class Plugin:
    """Common base: a name, a description and declared parameters."""

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    parameters: ClassVar[dict[str, Param]] = {}
    #: a typical parameter set as a model file writes it (quantity strings); the dashboard's
    #: "add" control offers the plugins that have one, and the contract tests validate it
    example: ClassVar[dict[str, Any]] = {}
    #: keys that the framework consumes itself and passes through untouched
    reserved: ClassVar[tuple[str, ...]] = ()
    #: pairs (a, b) of parameters of which exactly one must be given (``orders`` or ``frequencies``)
    exclusive: ClassVar[tuple[tuple[str, str], ...]] = ()

    def __init__(self, **params: Any) -> None:
        self.params = params

    @classmethod
    def validate_parameters(cls, raw: Mapping[str, Any], path: str = "") -> dict[str, Any]:
        """Check ``raw`` against :attr:`parameters`; return SI values with defaults filled."""
        out: dict[str, Any] = {}
        for key in raw:
            if key in cls.reserved:
                continue
            if key not in cls.parameters:
                raise InputError(
                    f"unknown parameter {key!r} for {cls.name!r}; {suggest(key, cls.parameters)}",
                    f"{path}.{key}" if path else key,
                )
        for key, spec in cls.parameters.items():
            p = f"{path}.{key}" if path else key
            if key in raw:
                out[key] = spec.validate(raw[key], p)
            elif spec.required:
                raise InputError(f"missing required parameter {key!r} of {cls.name!r}", p)
            elif spec.default is not None:
                out[key] = spec.validate(spec.default, p) if spec.kind != "any" else spec.default
            else:
                out[key] = None
        for a, b in cls.exclusive:
            if (out[a] is None) == (out[b] is None):
                raise InputError(f"give either {a} or {b} (one of the two)", f"{path}.{a}" if path else a)
        return out

    @classmethod
    def from_config(cls, raw: Mapping[str, Any], path: str = "") -> Plugin:
        return cls(**cls.validate_parameters(raw, path))


@dataclass(frozen=True)
class MemberMotion:
    """One member (pinion or gear) of a mesh as :meth:`DeviationModel.inertial_force` sees it.

    ``speed_ratio`` is the member's signed angular speed per unit driver speed
    (about +z), ``angle`` [rad] its rigid-body rotation at the base-period
    samples (``speed_ratio`` × driver angle), ``mass`` [kg] and
    ``polar_inertia`` / ``diametral_inertia`` [kg·m²] its rigid-body inertia.
    """

    role: str  # "pinion" or "gear"
    name: str  # the gear's name in the model file
    mass: float
    polar_inertia: float
    diametral_inertia: float
    speed_ratio: float
    angle: np.ndarray


class DeviationModel(Plugin):
    """A normal deviation e(M_i) on the cells of a mesh (paper §2, eq. 4).

    Sign convention: ``e > 0`` is excess material along the contact normal
    (that point touches earlier), ``e < 0`` is material removed (a relief).
    The framework sums all deviations of a mesh and forms the gap
    δe_s(M_i) = e_s(M*) − e_s(M_i) with e_s(M*) = max_i e_s(M_i) (eq. 2, 4).

    Hooks (every one but :meth:`normal_deviation` has a default), all with the
    argument order ``(pair, …)`` of :class:`StiffnessModel`:

    - :meth:`normal_deviation` ``(pair, cells)`` — e(M_i) on the cells;
    - :meth:`periods` ``(pair)`` — the member rotations the deviation repeats on;
    - :meth:`inertial_force` ``(pair, member)`` — a speed² inertial load (eq. 11–13);
    - :attr:`needs_flank_geometry` — False if the deviation works for gears
      given only by their circles (checked at load time);
    - :attr:`uniform_across_face` — True if e(M_i) does not vary across the
      face width (profile or pitch deviations): spur meshes with only such
      deviations keep the paper's averaged linearisation by default.

    ``reserved`` holds ``model`` (the plugin name).
    """

    reserved: ClassVar[tuple[str, ...]] = ("model",)
    #: whether the deviation needs the gears' flank geometry (module, teeth, …)
    needs_flank_geometry: ClassVar[bool] = True
    #: whether e(M_i) is the same across the face width (``linearisation="auto"`` reads it)
    uniform_across_face: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        _adapt_legacy_order(cls)

    def normal_deviation(self, pair: Any, cells: Any) -> np.ndarray:
        """Return e(M_i) [m] with the shape of ``cells.xi`` (positions × cells)."""
        raise NotImplementedError

    def periods(self, pair: Any) -> tuple[str, ...]:
        """Which rotation periods this deviation needs in the base period.

        A subset of ``("pinion", "gear")``: e.g. a pitch error on the pinion
        repeats once per pinion revolution. Empty for mesh-periodic deviations.
        """
        return ()

    def inertial_force(self, pair: Any, member: MemberMotion) -> np.ndarray | None:
        """Inertial load on ``member``'s node per (rad/s)² of driver speed, or None.

        Shape (6, N) over ``[x, y, z, rx, ry, rz]`` [N, N, N, N·m, N·m, N·m] at
        the N base-period samples (``member.angle``), at constant driver
        speed; the framework multiplies it by Ω_in² and adds it to the
        right-hand side (the Ĥ_s of eq. 13). Called once per member of the
        mesh; the default is None (a purely geometric deviation).
        """
        return None


def _adapt_legacy_order(cls: type) -> None:
    """Accept (with a DeprecationWarning) a ``normal_deviation(self, cells, mesh)`` override.

    gearframe < 0.2 called deviations as ``(cells, mesh)`` and stiffness
    models as ``(mesh, cells)``; both now take ``(pair, cells)``. A plugin
    written for the old order is recognised by its first parameter's name.
    """
    import inspect
    import warnings

    fn = cls.__dict__.get("normal_deviation")
    if fn is None:
        return
    names = list(inspect.signature(fn).parameters)
    if len(names) < 3 or names[1] != "cells":
        return
    warnings.warn(f"{cls.__module__}.{cls.__qualname__}.normal_deviation(self, cells, mesh): the argument "
                  "order is now (pair, cells); the old order is accepted for now", DeprecationWarning,
                  stacklevel=3)

    def normal_deviation(self, pair, cells):
        return fn(self, cells, pair)

    normal_deviation.__doc__ = fn.__doc__
    cls.normal_deviation = normal_deviation


class StiffnessModel(Plugin):
    """Stiffness of the thin-slice cells (paper §3.1, Fig. 2)."""

    reserved: ClassVar[tuple[str, ...]] = ("model",)
    #: whether the model needs the gears' flank geometry (module, teeth, …)
    needs_flank_geometry: ClassVar[bool] = True

    def stiffness_per_length(self, pair: Any, cells: Any) -> np.ndarray:
        """Stiffness per unit contact length [N/m/m] at each cell (shape of ``cells.xi``)."""
        raise NotImplementedError


class ElementType(Plugin):
    """A structural element usable in model files.

    The validated parameters are in ``self.params`` (SI floats); ``matrices()``
    returns (M, K, C) over the element's dofs, and ``dofs()`` names them as
    (local node, component) pairs.
    """

    reserved: ClassVar[tuple[str, ...]] = ("type", "shaft", "node")
    #: True if the matrices depend on the speed of the element's shaft (fluid-film bearings):
    #: the framework then calls :meth:`matrices_at` at every speed of a run (issue #18)
    speed_dependent: ClassVar[bool] = False

    def dofs(self) -> list[tuple[int, str]]:
        raise NotImplementedError

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        raise NotImplementedError

    def matrices_at(self, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, K, C) at shaft speed ``speed`` [rad/s, signed about +z]; default :meth:`matrices`."""
        return self.matrices()


@dataclass(frozen=True)
class NodeMotion:
    """Where an :class:`ExcitationModel` acts, as its :meth:`~ExcitationModel.node_load` sees it.

    ``speed_ratio`` is the shaft's signed angular speed per unit driver speed
    (about +z, the driver's being +1 or −1 by ``[operation] rotation``);
    ``driver_angle`` [rad] the base-period samples φ_j = 2π P j / N of the
    driver rotation, P = ``base_period_revolutions``.
    """

    shaft: str
    node: int
    speed_ratio: float
    driver_angle: np.ndarray
    base_period_revolutions: float

    @property
    def angle(self) -> np.ndarray:
        """Signed rotation of the shaft at the samples [rad]."""
        return self.speed_ratio * self.driver_angle

    def time(self, speed: float) -> np.ndarray:
        """Instants of the samples [s] at driver speed ``speed`` [rad/s]."""
        return self.driver_angle / speed


class ExcitationModel(Plugin):
    """An external periodic load at one node (model file ``[[excitations]]``, issue #18).

    Parameters ``shaft`` and ``node`` (checked against the model at load time)
    say where it acts. Hooks:

    - :meth:`orders` ``(speed_ratio)`` — the orders of the driver rotation the
      load contains; the base period is made a multiple of every one's period
      (a rational order p/q needs q driver revolutions per period of the shaft);
    - :meth:`node_load` ``(motion, speed)`` — the load (6, N) over
      ``[x, y, z, rx, ry, rz]`` [N, N, N, N·m, N·m, N·m] at the N base-period
      samples at driver speed ``speed`` [rad/s]; the framework adds Φᵀ of it to
      the right-hand side of eq. 22 (ISM and Newmark alike).

    A load whose content is fixed in Hz (not in orders) fits the base period
    only at some speeds; :meth:`node_load` then raises an InputError saying so.
    """

    reserved: ClassVar[tuple[str, ...]] = ("model",)

    def orders(self, speed_ratio: float) -> tuple[float, ...]:
        """Orders of the driver rotation (harmonics per driver revolution) in the load."""
        return ()

    def node_load(self, motion: NodeMotion, speed: float) -> np.ndarray:
        raise NotImplementedError


@dataclass
class Solution:
    """What a solver returns: the periodic steady state at the problem's N instants."""

    response: np.ndarray
    converged: bool
    iterations: int
    stable: bool | None = None
    residuals: list[float] = field(default_factory=list)
    info: dict[str, Any] = field(default_factory=dict)


class Solver(Plugin):
    """Solves a ParametricProblem (eq. 22 or 14) for its periodic response.

    Subclasses implement ``_solve(problem, **options)``; ``solve`` validates
    the options against :attr:`parameters` first. ``solve_batch`` solves a
    list of problems that differ only in period and force (the speeds of a
    run); the default loops over :meth:`solve`, a solver that can vectorise
    over speeds overrides it.

    ``uses_contact_model``: the solver can use the cells of the problem's
    optional :class:`~gearframe.solvers.ContactModel` (unilateral contact).
    ``gf.run`` then builds the problem with one, unless the solver's option
    ``contact`` is false, and does not warn about a loss of contact that the
    linearised excitations cannot represent (the solver sees it itself).
    """

    uses_contact_model: ClassVar[bool] = False
    #: a hint added to the warning when the solver did not converge
    convergence_hint: ClassVar[str] = ""
    #: how the solver solves a speed again where its options fail (its ``info["fallback"]``); sweeps name
    #: it in ``attrs["solver_fallback"]`` (issue 16, session 5)
    fallback_name: ClassVar[str] = ""

    def solve(self, problem: Any, **options: Any) -> Solution:
        opts = self.validate_parameters({**self.params_raw(), **options}, f"solver {self.name}")
        return self._solve(problem, **opts)

    def solve_batch(self, problems: Sequence[Any], **options: Any) -> list[Solution]:
        """Solve every problem (problems that differ only in period and force); the default loops."""
        return [self.solve(p, **options) for p in problems]

    def follow_branch(self, problem: Any, frequency_range: tuple[float, float], **options: Any) -> dict[str, Any]:
        """The branch hook of ``gf.continuation`` (see ``HarmonicBalance.follow_branch``); a solver that
        can follow a branch of orbits overrides it (:meth:`follows_branches`)."""
        raise NotImplementedError(f"solver {self.name!r} cannot follow a branch")

    @classmethod
    def follows_branches(cls) -> bool:
        """Whether the solver overrides :meth:`follow_branch` (``gf.continuation`` can use it)."""
        return cls.follow_branch is not Solver.follow_branch

    def wants_contact_model(self, options: Mapping[str, Any]) -> bool:
        """Whether a problem for this solver with these options should carry a ContactModel."""
        return bool(self.uses_contact_model and options.get("contact", True))

    def params_raw(self) -> dict[str, Any]:
        return {k: v for k, v in self.params.items() if v is not None}

    def _solve(self, problem: Any, **options: Any) -> Solution:
        raise NotImplementedError

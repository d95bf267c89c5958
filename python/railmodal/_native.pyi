"""Type stubs of railmodal's compiled core, ``railmodal._native``.

Everything here is re-exported by ``railmodal``; import it from there.
Units are SI throughout (kg, m, s, N/m, N·s/m, kg·m², rad).
"""

import os
from typing import Any, Mapping, Optional, Sequence, Union, final

import numpy as np
import numpy.typing as npt

from ._results import FrequencyResponse, Modes, Response, Sweep

__all__ = [
    "LazyReport",
    "Model",
    "ModelError",
    "ModelWarning",
    "NumericalError",
    "Problem",
    "RequestError",
    "Scenario",
    "Study",
    "__version__",
]

__version__: str

_Path = Union[str, "os.PathLike[str]"]

@final
class Model:
    """A validated vehicle model: rigid plates on vertical springs and dampers.

    Made by :meth:`load` or :meth:`from_ron`, never directly. Immutable:
    :meth:`with_parameters` returns a new model.
    """

    def __reduce__(self) -> tuple[Any, ...]:
        """A pickle: the model's text with its current parameter values."""
    @staticmethod
    def load(path: _Path) -> "Model":
        """Reads and validates the model file at ``path``.

        Messages name the file by ``path`` as given. Raises
        :class:`ModelError` if the file is not a valid model, ``OSError`` if
        it cannot be read, ``UnicodeDecodeError`` if it is not UTF-8;
        warnings are issued as :class:`ModelWarning`.
        """
    @staticmethod
    def from_ron(text: str, name: str = "<string>") -> "Model":
        """Validates the model file text ``text``; ``name`` is the file name
        used in messages.

        Raises :class:`ModelError` if the text is not a valid model;
        warnings are issued as :class:`ModelWarning`.
        """
    @property
    def name(self) -> str:
        """The model's free-text name (its ``name:`` field)."""
    @property
    def file(self) -> str:
        """The file name used in messages (the path given to :meth:`load`,
        or the ``name`` given to :meth:`from_ron`)."""
    @property
    def parameters(self) -> dict[str, float]:
        """The named parameters, name → value in SI units (a new dict, in
        file order; changing it does not change the model)."""
    @property
    def dofs(self) -> list[str]:
        """The degrees of freedom, ``"<body>.<dof>"``, in the order of every
        vector and matrix: by body in file order, then bounce (m), roll
        (rad), pitch (rad)."""
    def with_parameters(self, **values: float) -> "Model":
        """A copy of the model with the named parameters set to new values
        (SI units); the model itself is unchanged.

        Raises :class:`ModelError` (``line`` and ``column`` ``None``) if a
        name is not a parameter of the model (each unknown name is one
        problem, with the closest name suggested in ``help``), or if a value
        is not finite, is out of range, or makes the model invalid.
        """
    def check(self, scenario: Optional["Scenario"] = None) -> dict[str, Any]:
        """The model (and scenario) summarised once its static equilibrium
        is known to exist: the dict of ``railmodal check --format json``.
        Raises :class:`NumericalError` if a motion no spring holds."""
    def static(self) -> dict[str, Any]:
        """The static equilibrium under gravity: the dict of ``railmodal
        static --format json``, ``displacement`` (m, rad) an array."""
    def matrices(
        self, symbolic: bool = False, normalised: bool = False, symbols: Optional[Sequence[str]] = None
    ) -> dict[str, Any]:
        """``M q'' + B q' + K q = Ke h + Be h' + g`` as arrays (the keys of
        ``railmodal matrices --format json``), or with ``symbolic=True`` as
        formulas ``sympy.parse_expr`` reads."""
    def modes(self) -> Modes:
        """The natural frequencies and mass-normalised mode shapes, and the
        damped modes when the model has dampers."""
    def polynomial(
        self,
        residues: bool = False,
        symbolic: bool = False,
        symbols: Optional[Sequence[str]] = None,
        budget: int = ...,
    ) -> dict[str, Any]:
        """The frequency polynomial ``det(M λ + K)`` by two routes and its
        roots (``railmodal polynomial --format json``), or its coefficients
        as formulas with ``symbolic=True``."""
    def frf(
        self,
        output: str,
        frequencies: npt.ArrayLike,
        input: Optional[str] = None,
        track: Optional[str] = None,
        speed: Optional[float] = None,
    ) -> FrequencyResponse:
        """H(iω) of channel ``output`` at ``frequencies`` (Hz) to one rail
        link's height (``input``) or to a harmonic track profile
        (``track`` in ``"in-phase"``, ``"antiphase"``, ``"left"``,
        ``"right"``, at ``speed`` m/s)."""
    def sweep(self, parameter: str, values: npt.ArrayLike) -> Sweep:
        """Natural frequencies against ``parameter`` over ``values``, modes
        tracked by shape; Ctrl-C stops it at the next step."""
    def respond(
        self,
        scenario: "Scenario",
        outputs: Union[str, Sequence[str], None] = None,
        contact: str = "one-sided",
        at: Optional[Sequence[Union[float, str]]] = None,
        extremes: bool = False,
        absolute: bool = False,
        wheels: bool = True,
    ) -> Response:
        """The closed-form time response to ``scenario``: channel groups or
        names in ``outputs`` (default all), ``contact`` ``"one-sided"`` or
        ``"linear"``, ``at`` times (s; ``"T-"`` just before T) instead of the
        grid."""
    def compare(
        self,
        scenario: "Scenario",
        measured: Union[_Path, Mapping[str, npt.ArrayLike]],
        contact: str = "one-sided",
        absolute: bool = False,
        align: bool = False,
        offset: Optional[float] = None,
        map: Optional[Mapping[str, str]] = None,
    ) -> dict[str, Any]:
        """The response against a measured record (a CSV path, or a mapping
        with ``"t"`` and one array per channel): the dict of ``railmodal
        compare --format json``; ``align``/``offset`` are ``--align`` and
        ``--offset``, ``map={"LVDT-1": "body.bounce"}`` is ``--map``."""
    def fit(
        self,
        scenario: "Scenario",
        measured: Union[_Path, Mapping[str, npt.ArrayLike]],
        parameters: Union[Sequence[str], Mapping[str, Optional[tuple[float, float]]]],
        contact: str = "one-sided",
        absolute: bool = False,
        max_iterations: int = 50,
        align: bool = False,
        offset: Optional[float] = None,
        map: Optional[Mapping[str, str]] = None,
    ) -> dict[str, Any]:
        """Least squares of the response on a measured record over the
        named parameters (optionally bounded): the dict of ``railmodal fit
        --format json``; ``align``/``offset`` are ``--align`` and
        ``--offset``, ``map`` is ``--map``."""
    def verify(
        self,
        scenario: "Scenario",
        method: str = "rk45",
        contact: str = "one-sided",
        tolerance: float = 1e-6,
        rk45_tolerance: float = ...,
        step: Optional[float] = None,
    ) -> dict[str, Any]:
        """The closed form against a numeric stepper (``"rk45"`` or
        ``"newmark"``): the dict of ``railmodal verify --format json``."""

@final
class Scenario:
    """A validated scenario: a run at constant speed over two rail profiles.

    Made by :meth:`load` or :meth:`from_ron` for a model, never directly.
    Immutable. Units are SI (m, s, m/s).
    """

    @staticmethod
    def _from_texts(text: str, file: str, model: Model, profiles: Sequence[tuple[str, str, str]]) -> "Scenario":
        """Rebuilds a pickled scenario from its texts and model."""
    def __reduce__(self) -> tuple[Any, ...]:
        """A pickle: the scenario's text, its model and its profiles."""
    @staticmethod
    def load(path: _Path, model: Model) -> "Scenario":
        """Reads and validates the scenario file at ``path`` for ``model``.

        Raises :class:`ModelError` if the file is not a valid scenario,
        ``OSError`` if it cannot be read, ``UnicodeDecodeError`` if it is not
        UTF-8; warnings are issued as :class:`ModelWarning`.
        """
    @staticmethod
    def from_ron(text: str, model: Model, name: str = "<string>") -> "Scenario":
        """Validates the scenario file text ``text`` for ``model``; ``name``
        is the file name used in messages."""
    @property
    def name(self) -> str:
        """The scenario's free-text name (its ``name:`` field)."""
    @property
    def parameters(self) -> dict[str, float]:
        """The scenario's named parameters (its ``parameters:`` block), name
        → value in SI units (a new dict, in file order)."""
    @property
    def file(self) -> str:
        """The file name used in messages."""

@final
class Study:
    """A study: a model, a scenario and the factors varied over them (a
    study file, ``railmodal template study``), with one row per
    configuration.

    Made by :meth:`load` or :meth:`from_ron`. Immutable and picklable: a
    pickle carries the texts of the study, model, scenario and profile
    files, so a worker that unpickles it reads no file.
    """

    @staticmethod
    def load(path: _Path) -> "Study":
        """Reads the study file at ``path``, its model and scenario
        (relative to it) and their profiles."""
    @staticmethod
    def from_ron(text: str, name: str = "<string>", directory: Optional[_Path] = None) -> "Study":
        """The study file text ``text``, its model and scenario paths
        relative to ``directory`` (default: the current directory)."""
    @staticmethod
    def _from_texts(
        study: tuple[str, str],
        model: tuple[str, str],
        scenario: tuple[str, str],
        profiles: Sequence[tuple[str, str, str]],
        tables: Sequence[tuple[str, str, str]] = ...,
    ) -> "Study":
        """Rebuilds a pickled study from its texts."""
    def __reduce__(self) -> tuple[Any, ...]: ...
    @property
    def name(self) -> str:
        """The study's free-text name."""
    @property
    def columns(self) -> list[str]:
        """The table's column names, in order (those of ``railmodal study``)."""
    def __len__(self) -> int:
        """The number of configurations."""
    def partitions(self, n: int) -> list[tuple[int, int]]:
        """``n`` slices ``(start, end)`` of the configurations, in order, as
        ``railmodal study --shard K/n`` cuts them (empty ones left out)."""
    def run(self, jobs: Optional[int] = None, start: int = 0, end: Optional[int] = None) -> Any:
        """The rows of configurations ``start`` to ``end`` (default: all) as
        a pandas DataFrame with ``railmodal study``'s columns and values,
        computed ``jobs`` at a time (default: the machine's cores) with the
        interpreter released."""

@final
class Problem:
    """One problem of a model or scenario: what is wrong, where, and what
    would be right."""

    @property
    def file(self) -> str:
        """The file name as given."""
    @property
    def message(self) -> str:
        """What is wrong, one line."""
    @property
    def line(self) -> Optional[int]:
        """1-based line; ``None`` for a value given from Python."""
    @property
    def column(self) -> Optional[int]:
        """1-based column in characters; ``None`` for a value given from
        Python."""
    @property
    def help(self) -> Optional[str]:
        """What would be right, if there is something to say."""

class ModelError(ValueError):
    """A model or scenario that is not valid, or a value that would make it
    invalid.

    ``str(error)`` is the text ``railmodal check`` prints to standard error
    for the same input, summary line included. The attributes are those of
    the first problem; ``errors`` holds every problem (empty, with the other
    attributes ``None``, for an instance made in Python).
    """

    file: Optional[str]
    line: Optional[int]
    column: Optional[int]
    help: Optional[str]
    errors: Sequence[Problem]

class NumericalError(ArithmeticError):
    """A valid model whose equations railmodal refuses to solve; the text is
    the command line's, located at the body at fault where there is one."""

class RequestError(ValueError):
    """A request the model cannot serve (an unknown channel, link or
    parameter; a value out of range): the command line's message, with
    ``help`` what would be right."""

    help: Optional[str]

@final
class LazyReport:
    """A report's JSON, built when first read."""

    def load(self) -> dict[str, Any]:
        """The report as the command's JSON parsed by :mod:`json`."""

class ModelWarning(UserWarning):
    """Something in a model or scenario file that is allowed but probably
    not meant; the message is the command line's located warning."""

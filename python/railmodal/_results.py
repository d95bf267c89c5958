"""The results of railmodal's analyses as Python objects.

Each is built from the command line's own JSON report for the same call
(parsed by :mod:`json`, so every number is the CLI's to the last digit),
with numpy arrays where a user computes with the values. pandas is used
only by the ``to_pandas`` methods, and imported only there.
"""

from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

__all__ = ["FrequencyResponse", "Modes", "Response", "Sweep"]


def _pandas() -> Any:
    try:
        import pandas  # type: ignore[import-untyped]
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise ImportError("to_pandas() needs pandas: pip install pandas") from error
    return pandas


def _arrays(report: Dict[str, Any], keys: Sequence[str]) -> Dict[str, Any]:
    """``report`` with the lists under ``keys`` as float arrays."""
    for key in keys:
        if key in report and report[key] is not None:
            report[key] = np.asarray(report[key], dtype=float)
    return report


def static_equilibrium(report: Dict[str, Any]) -> Dict[str, Any]:
    """``static --format json`` with ``displacement`` as an array."""
    return _arrays(report, ["displacement"])


def matrices(report: Dict[str, Any]) -> Dict[str, Any]:
    """``matrices --format json`` with every matrix and vector an array
    (an input matrix of a model with no rail links has shape (n, 0))."""
    n = len(report["dofs"])
    for key, value in report.items():
        if key in ("model", "dofs", "inputs"):
            continue
        array = np.asarray(value, dtype=float)
        if array.ndim == 1 and array.size == 0 and key not in ("gravity", "normalised_scale"):
            array = np.zeros((n, 0))
        report[key] = array
    return report


def polynomial(report: Dict[str, Any]) -> Dict[str, Any]:
    """``polynomial --format json`` with the coefficient, root and error
    lists as arrays (``roots`` an (n, 2) array of [re, im]; a repeated
    root's condition number is ``nan``)."""
    report["root_condition_numbers"] = [np.nan if kappa is None else kappa for kappa in report["root_condition_numbers"]]
    return _arrays(
        report,
        [
            "coefficients",
            "coefficients_from_eigenvalues",
            "normalised_coefficients",
            "route_relative_differences",
            "roots",
            "roots_omega_rad_s",
            "eigen_omega_rad_s",
            "root_relative_errors",
            "root_condition_numbers",
        ],
    )


class Modes:
    """Natural frequencies and mode shapes of a model (:meth:`Model.modes`).

    Attributes (numpy arrays; mode k is index k, ascending by frequency):

    - ``frequencies_hz`` (n,): f, Hz; ``omega`` (n,): ω, rad/s;
    - ``shapes`` (n, n): column k is mode k's mass-normalised shape φ
      (Φᵀ M Φ = I), rows the DOFs ``dofs``;
    - ``dof_shares`` (n, n): column k is mode k's share of kinetic energy
      per DOF (non-negative, summing to 1);
    - ``damping_ratios`` (n,): ζ of the damped mode of the same shape
      (``nan`` when undamped or when the damped modes do not pair);
    - ``descriptions``: one line per mode ("body bounce + pitch (in phase)");
    - ``damped``: the damped modes, a list of dicts (``None`` when the model
      has no dampers), and ``damped_eigenvalues`` (complex array);
    - ``report``: the whole dict of ``railmodal modes --format json``.
    """

    def __init__(
        self,
        model: str,
        dofs: List[str],
        frequencies_hz: np.ndarray,
        omega: np.ndarray,
        shapes: np.ndarray,
        dof_shares: np.ndarray,
        damping_ratios: np.ndarray,
        descriptions: List[str],
        report: Any,
    ) -> None:
        self.model = model
        self.dofs = dofs
        self.frequencies_hz = frequencies_hz
        self.omega = omega
        self.shapes = shapes
        self.dof_shares = dof_shares
        self.damping_ratios = damping_ratios
        self.descriptions = descriptions
        self._lazy = report
        self._report: Optional[Dict[str, Any]] = None

    @property
    def report(self) -> Dict[str, Any]:
        """The whole dict of ``railmodal modes --format json`` (built on
        first access)."""
        if self._report is None:
            self._report = self._lazy.load()
        return self._report

    @property
    def damped(self) -> Optional[List[Dict[str, Any]]]:
        """The damped modes (``report["damped_modes"]``), ``None`` without
        dampers."""
        return self.report.get("damped_modes")

    @property
    def damped_eigenvalues(self) -> Optional[np.ndarray]:
        """The damped modes' eigenvalues λ (complex, 1/s; Im λ ≥ 0)."""
        damped = self.damped
        return None if damped is None else np.array([complex(*mode["eigenvalue"]) for mode in damped], dtype=complex)

    def __len__(self) -> int:
        return len(self.frequencies_hz)

    def __repr__(self) -> str:
        hz = ", ".join(f"{f:.4g}" for f in self.frequencies_hz)
        return f"<railmodal.Modes of {self.model!r}: {len(self)} modes, f = [{hz}] Hz>"

    def to_pandas(self) -> Any:
        """The natural-frequency table as a DataFrame indexed by mode number:
        ``frequency_hz``, ``omega_rad_s``, ``damping_ratio``, ``description``,
        then one ``share_<dof>`` column per DOF (needs pandas)."""
        pandas = _pandas()
        table: Dict[str, Any] = {
            "frequency_hz": self.frequencies_hz,
            "omega_rad_s": self.omega,
            "damping_ratio": self.damping_ratios,
            "description": self.descriptions,
        }
        for i, dof in enumerate(self.dofs):
            table[f"share_{dof}"] = self.dof_shares[i]
        return pandas.DataFrame(table, index=pandas.Index(np.arange(1, len(self) + 1), name="mode"))


class Response:
    """A time response (:meth:`Model.respond`).

    - ``t``: the times, s (a float array);
    - ``values``: samples × channels, Fortran-ordered, so each channel is a
      contiguous column;
    - ``channels``: channel name → its array (a view of ``values``, no copy);
      ``response["body.bounce"]`` is the same;
    - ``units``, ``measures``: channel name → unit (``"m"``, ``"m/s^2"``, …)
      and measure (``"displacement"``, ``"force"``, …);
    - ``limits``: with ``at=``, per row ``"at"`` or ``"before"`` (the left
      limit); otherwise ``None``;
    - ``summary``: the dict of ``respond --summary --format json`` (modal
      basis, contact events, per wheel its smallest force and flights, and
      with ``extremes=True`` every channel's extremes).
    """

    def __init__(
        self,
        t: np.ndarray,
        values: np.ndarray,
        channels: Sequence[Tuple[str, str, str]],
        limits: Optional[List[str]],
        summary: Dict[str, Any],
    ) -> None:
        self.t = t
        self.values = values
        self.names: List[str] = [name for name, _, _ in channels]
        self.channels: Dict[str, np.ndarray] = {name: values[:, c] for c, name in enumerate(self.names)}
        self.measures: Dict[str, str] = {name: measure for name, measure, _ in channels}
        self.units: Dict[str, str] = {name: unit for name, _, unit in channels}
        self.limits = limits
        self.summary = summary

    def __getitem__(self, name: str) -> np.ndarray:
        return self.channels[name]

    def __iter__(self) -> Any:
        return iter(self.names)

    def __len__(self) -> int:
        return len(self.names)

    def __repr__(self) -> str:
        return (
            f"<railmodal.Response of {self.summary['model']!r} over {self.summary['scenario']!r}: "
            f"{len(self.t)} samples × {len(self.names)} channels, contact {self.summary['contact']}>"
        )

    def to_pandas(self) -> Any:
        """The samples as a DataFrame indexed by ``t`` (s), one column per
        channel (needs pandas; the values are copied)."""
        pandas = _pandas()
        return pandas.DataFrame(self.values, index=pandas.Index(self.t, name="t"), columns=self.names)


class FrequencyResponse:
    """H(iω) over frequencies (:meth:`Model.frf`): ``frequency_hz``,
    ``h`` (complex array), ``magnitude``, ``phase_deg`` (in (−180, 180]),
    ``unit`` (the output's per metre of rail height), and ``report``, the
    dict of ``railmodal frf --format json``."""

    def __init__(self, report: Dict[str, Any]) -> None:
        self.report = report
        self.output: str = report["output"]
        self.unit: str = report["unit"]
        self.frequency_hz = np.asarray(report["frequency_hz"], dtype=float)
        self.magnitude = np.asarray(report["magnitude"], dtype=float)
        self.phase_deg = np.asarray(report["phase_deg"], dtype=float)
        self.h = np.asarray(report["real"], dtype=float) + 1j * np.asarray(report["imaginary"], dtype=float)

    def __repr__(self) -> str:
        return f"<railmodal.FrequencyResponse of {self.output!r} [{self.unit}] at {len(self.frequency_hz)} frequencies>"

    def to_pandas(self) -> Any:
        """``magnitude``, ``phase_deg``, ``real``, ``imaginary`` indexed by
        ``frequency_hz`` (needs pandas)."""
        pandas = _pandas()
        return pandas.DataFrame(
            {"magnitude": self.magnitude, "phase_deg": self.phase_deg, "real": self.h.real, "imaginary": self.h.imag},
            index=pandas.Index(self.frequency_hz, name="frequency_hz"),
        )


class Sweep:
    """Natural frequencies against a parameter (:meth:`Model.sweep`):
    ``values`` (steps,), ``frequencies_hz`` (steps, modes): column c is the
    curve that starts as the c-th lowest mode at the first value, tracked
    by shape."""

    def __init__(self, model: str, parameter: str, values: np.ndarray, frequencies_by_mode: np.ndarray) -> None:
        self.model = model
        self.parameter = parameter
        self.values = values
        self.frequencies_hz = np.ascontiguousarray(frequencies_by_mode.T)

    def __repr__(self) -> str:
        return f"<railmodal.Sweep of {self.model!r} over {self.parameter}: {self.frequencies_hz.shape[0]} values>"

    def to_pandas(self) -> Any:
        """One ``mode<k>_hz`` column per curve, indexed by the parameter's
        values (the CSV of ``railmodal sweep``; needs pandas)."""
        pandas = _pandas()
        columns = [f"mode{k + 1}_hz" for k in range(self.frequencies_hz.shape[1])]
        return pandas.DataFrame(self.frequencies_hz, index=pandas.Index(self.values, name=self.parameter), columns=columns)


def study_table(columns: Sequence[Tuple[str, str, Any]]) -> Any:
    """A study's rows (:meth:`Study.run`) as a pandas DataFrame: each
    column ``(name, kind, values)`` (numbers and counts as numpy arrays,
    the rest as lists) with its dtype — ``integer`` int64,
    ``number`` float64 (NaN where ``railmodal study`` leaves the cell
    empty), ``text`` object (None where empty), ``flag`` bool (object with
    None where empty)."""
    pandas = _pandas()
    data: Dict[str, Any] = {}
    for name, kind, values in columns:
        if kind == "integer":
            data[name] = np.asarray(values, dtype=np.int64)
        elif kind == "number":
            data[name] = np.asarray(values, dtype=float)
        elif kind == "flag" and all(value is not None for value in values):
            data[name] = np.asarray(values, dtype=bool)
        else:
            data[name] = pandas.Series(values, dtype=object)
    return pandas.DataFrame(data, columns=[name for name, _, _ in columns])

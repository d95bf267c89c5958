"""railmodal: closed-form modal analysis of the vertical oscillation of
asymmetric rail and road vehicles modelled as rigid plates on linear springs
and dampers.

The same models and scenarios as the ``railmodal`` command line (see
``docs/format.md``), validated by the same code, with the same messages::

    import railmodal

    model = railmodal.Model.load("fixtures/models/wagon.ron")
    model.parameters        # {'m_b': 9000.0, 'm_bogie': 2200.0, ...}
    model.dofs              # ['body.bounce', 'body.roll', ...]
    heavier = model.with_parameters(m_b=12000.0)

All quantities are in SI units (kg, m, s, N/m, N·s/m, kg·m², rad).

Errors: :class:`ModelError` (a ``ValueError``) for input that is not valid,
whose ``str()`` is the command line's located diagnostic;
:class:`NumericalError` (an ``ArithmeticError``) for a valid model whose
equations railmodal refuses to solve. Warnings: :class:`ModelWarning` (a
``UserWarning``), issued through :mod:`warnings`.
"""

from ._native import (
    Model,
    ModelError,
    ModelWarning,
    NumericalError,
    Problem,
    RequestError,
    Scenario,
    Study,
    __version__,
)
from ._results import FrequencyResponse, Modes, Response, Sweep

__all__ = [
    "FrequencyResponse",
    "Model",
    "ModelError",
    "ModelWarning",
    "NumericalError",
    "Modes",
    "Problem",
    "RequestError",
    "Response",
    "Scenario",
    "Study",
    "Sweep",
    "__version__",
]

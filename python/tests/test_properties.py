"""Property tests over random asymmetric plates against scipy: the modes
against ``scipy.linalg.eigh`` on the same M and K, and the closed-form
response against ``scipy.signal.lsim`` where the track inputs are
piecewise linear on the grid (then lsim's first-order hold is exact, and
the two differ by rounding and the matrix exponential's accuracy only).
"""

import numpy as np
import scipy.linalg
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st

import railmodal

# Centimetre grids: every spring's plan x, the ramps' ends and the speed
# (1 m/s) put each wheel's breakpoints on the 10 ms output grid.
CM = st.integers


@st.composite
def plates(draw):
    """A plate bouncing, rolling and pitching on four springs, one near each
    corner at its own distance, off-centre mass and unequal stiffnesses:
    no symmetry for a solver to lean on."""
    mass = draw(st.floats(20.0, 2000.0))
    jx = mass * draw(st.floats(0.02, 0.5))
    jy = mass * draw(st.floats(0.05, 1.0))
    dxy = draw(CM(-30, 30)) / 100 * min(jx, jy)
    springs = []
    for index, (sx, sy) in enumerate([(1, 1), (-1, 1), (-1, -1), (1, -1)]):
        x = sx * draw(CM(20, 120)) / 100
        y = sy * draw(CM(10, 80)) / 100
        k = draw(st.floats(1e4, 1e6))
        rail = "Left" if sy > 0 else "Right"
        springs.append(f'Link(name: "k{index}", at: ({x}, {y}), upper: "plate", lower: Rail({rail}), stiffness: {k})')
    cx, cy = draw(CM(-10, 10)) / 100, draw(CM(-10, 10)) / 100
    return f"""Model(
    name: "random plate",
    bodies: [Body(name: "plate", dofs: [Bounce, Roll, Pitch], mass: {mass},
                  centre_of_mass: ({cx}, {cy}, 0.3), inertia: (jx: {jx}, jy: {jy}, dxy: {dxy}))],
    links: [{", ".join(springs)}],
)"""


@settings(max_examples=40, deadline=None)
@given(plates())
def test_modes_are_scipys_generalised_eigenvalues(text):
    model = railmodal.Model.from_ron(text, name="random.ron")
    matrices = model.matrices()
    mass, stiffness = matrices["mass"], matrices["stiffness"]
    expected = scipy.linalg.eigh(stiffness, mass, eigvals_only=True)
    modes = model.modes()
    omega_squared = modes.omega**2
    # Both backward stable: ω² agree to a few n·ε of the largest.
    assert np.allclose(omega_squared, expected, rtol=1e-10, atol=1e-12 * expected.max())
    # Mass-normalised shapes that solve K φ = ω² M φ.
    phi = modes.shapes
    assert np.allclose(phi.T @ mass @ phi, np.eye(len(modes)), atol=1e-10)
    residual = stiffness @ phi - mass @ phi * omega_squared
    assert np.abs(residual).max() <= 1e-9 * np.abs(stiffness).max() * np.abs(phi).max()


@settings(max_examples=25, deadline=None)
@given(plates(), CM(0, 50), CM(2, 60), CM(-40, 40), CM(2, 60), CM(-20, 20))
def test_responses_are_lsims_on_a_piecewise_linear_track(text, left_start, left_length, right_start, right_length, millimetres):
    height = millimetres / 1000
    model = railmodal.Model.from_ron(text, name="random.ron")
    # A rise under the left rail, a fall of half its height under the right
    # one, each continuous and linear between centimetre breakpoints.
    left = (left_start / 100, left_length / 100, height)
    right = ((50 + right_start) / 100, right_length / 100, -height / 2)
    ramps = {"left rail": left, "right rail": right}
    scenario = railmodal.Scenario.from_ron(
        f"""Scenario(name: "ramps", speed: 1.0, start: -2.0, duration: 4.0, step: 0.01,
        track: (left: [Ramp(start: {left[0]}, length: {left[1]}, height: {left[2]})],
                right: [Ramp(start: {right[0]}, length: {right[1]}, height: {right[2]})]))""",
        model,
    )
    response = model.respond(scenario, outputs="displacement", contact="linear")
    matrices = model.matrices()
    mass, stiffness, input_stiffness = matrices["mass"], matrices["stiffness"], matrices["input_stiffness"]
    n = len(model.dofs)
    # M q'' + K q = Ke h as x' = A x + B h, x = (q, q'), from rest.
    solve = np.linalg.solve
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-solve(mass, stiffness), np.zeros((n, n))]])
    b = np.vstack([np.zeros((n, input_stiffness.shape[1])), solve(mass, input_stiffness)])
    c = np.hstack([np.eye(n), np.zeros((n, n))])
    links = {link["name"]: link for link in model.check()["links"]}
    # A link at plan x sees h(start + V t + x), start −2 m, V = 1 m/s.
    heights = np.column_stack(
        [_ramp(*ramps[links[name]["lower"]], -2.0 + response.t + links[name]["at"][0]) for name in matrices["inputs"]]
    )
    _, expected, _ = scipy.signal.lsim((a, b, c, np.zeros((n, b.shape[1]))), heights, response.t, interp=True)
    for i, dof in enumerate(model.dofs):
        scale = max(np.abs(expected[:, i]).max(), 1e-12)
        # lsim's matrix exponential carried over 400 steps keeps about 1e-10
        # of the peak; 1e-7 leaves room and still catches any wrong term.
        assert np.abs(response[dof] - expected[:, i]).max() <= 1e-7 * scale, dof


def _ramp(start, length, height, s):
    """A ramp's height at track positions ``s``: 0, then linear to
    ``height`` over ``length``, then ``height``."""
    return height * np.clip((s - start) / length, 0.0, 1.0)

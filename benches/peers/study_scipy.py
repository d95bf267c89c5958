#!/usr/bin/env python3
"""A derailment-risk study against the same study integrated by scipy's
`solve_ivp` with events, in one run.

Not run by CI; needs a release build of the command line and the Python
package (`python/test.sh` builds one into python/.venv, with numpy and
scipy):

    python/.venv/bin/python benches/peers/study_scipy.py
        [--railmodal target/release/railmodal] [--runs 3] [--rtol 1e-10] [--max-step 1e-3]

The study is fixtures/studies/loads-A-B.ron: the undamped flat wagon with
loads A and B over the three wedges of case III at three heights (six
configurations, 30 s each, one-sided contact: wheels lift and land).

The peer integrates the same equations in physical coordinates: the
matrices M, K, Ke of each configuration (`Model.matrices()`), the static
rail forces Q₀ (`Model.static()`), and the rail height under each wheel
as an exact function of time (the wheels' places from the model file, the
wedges from the scenario's). A massless undamped wheel presses with
max(0, Q₀ + k(h − aᵀq)) (a = Ke's column over k), so lift-off and
touchdown are the zeros of that argument: `solve_ivp` (RK45, `max_step`
and `rtol` as given), restarted at every breakpoint of the track, with
one event function per wheel counts each wheel's flights (a wedge's drop
lifts a wheel at the instant itself, counted from the jump). railmodal is timed
as a process (`railmodal study`, its CSV written to a file: start-up,
parsing, every configuration and every column); the peer as its
integration calls alone. The script prints both, their ratio, and whether
each wheel's number of flights agrees with railmodal's `<link>:flights`.
"""

import argparse
import io
import re
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas
from scipy.integrate import solve_ivp

import railmodal

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "fixtures" / "studies"


def configurations():
    """The study's six (y_load, h_w) pairs, in its order (the last fastest)."""
    return [(y, h) for y in (0.0, -0.9) for h in (0.01, 0.02, 0.03)]


def problem(y_load: float, h_w: float):
    """What the peer integrates for one configuration: M, the suspension's
    stiffness, each rail link's deflection row a, k and static force Q₀, and
    each wheel's rail height as an exact function of time with its
    breakpoints."""
    model = railmodal.Model.load(STUDIES / "wagon-load.ron").with_parameters(y_load=y_load)
    matrices = model.matrices()
    links = matrices["inputs"]
    mass, stiffness = np.array(matrices["mass"]), np.array(matrices["stiffness"])
    k = model.parameters["k_p"]
    rows = np.array(matrices["input_stiffness"]) / k  # a_j: the link's deflection row
    static = {link["name"]: link["force"] for link in model.static()["links"]}
    q0 = np.array([static[name] for name in links])
    # The suspension alone: K without the rail links' own k a aᵀ.
    suspension = stiffness - k * rows @ rows.T
    # Each wheel's place and rail (the model file), and the scenario's
    # wedges: a wheel at x is over s = start + v t + x; a wedge rises from
    # 0 at s₀ to its height at s₀ + L and drops back at once.
    model_text = (STUDIES / "wagon-load.ron").read_text()
    wheel = {
        name: (float(x), rail)
        for name, x, rail in re.findall(r'Link\(name: "([^"]+)", at: \(([-0-9.]+), [-0-9.]+\),[^)]*Rail\((\w+)\)', model_text)
    }
    scenario_text = (STUDIES / "wedges-III-h.ron").read_text()
    wedges = {
        rail: [(float(s0), float(length)) for s0, length in re.findall(r"Wedge\(start: ([-0-9.]+), length: ([-0-9.]+)", side)]
        for rail, side in zip(("Left", "Right"), scenario_text.split("right:"))
    }
    start, speed, end = -6.6, 1.0, 30.0
    places = [wheel[name] for name in links]

    def heights(t):
        out = np.zeros(len(links))
        for j, (x, rail) in enumerate(places):
            s = start + speed * t + x
            for s0, length in wedges[rail]:
                if s0 <= s < s0 + length:
                    out[j] += h_w * (s - s0) / length
        return out

    times = sorted(
        (edge - start - x) / speed
        for x, rail in places
        for s0, length in wedges[rail]
        for edge in (s0, s0 + length)
        if 0.0 < (edge - start - x) / speed < end
    )
    # Two wheels' breakpoints a rounding apart are one.
    breakpoints = [t for i, t in enumerate(times) if i == 0 or t - times[i - 1] > 1e-9]
    return mass, suspension, rows, k, q0, heights, breakpoints, links, end


def integrate(mass, suspension, rows, k, q0, heights, breakpoints, end, rtol, max_step):
    """Each wheel's number of flights (lift-offs), by solve_ivp with events,
    restarted at every breakpoint of the track (a wedge's drop lifts a
    wheel at the instant itself, which no event function sees: it is
    counted from the jump)."""
    n, wheels = mass.shape[0], rows.shape[1]
    inverse = np.linalg.inv(mass)

    def argument(t, q):
        return q0 + k * (heights(t) - rows.T @ q)

    def rhs(t, y):
        q, v = y[:n], y[n:]
        force = np.maximum(k * (heights(t) - rows.T @ q), -q0)  # a wheel cannot pull the rail down
        return np.concatenate([v, inverse @ (-suspension @ q + rows @ force)])

    def event(j):
        def crossing(t, y):
            return q0[j] + k * (heights(t)[j] - rows[:, j] @ y[:n])

        crossing.direction = -1.0  # a lift-off: the argument falls through 0
        return crossing

    counts = [0] * wheels
    y = np.zeros(2 * n)
    edges = [0.0, *(t for t in breakpoints if t < end), end]
    for a, b in zip(edges, edges[1:]):
        # Across a jump of the track: a wheel pressing just before and not
        # just after lifts at the jump (and is then in the air at the
        # segment's start, where its event function may fire again).
        lifted = [False] * wheels
        if a > 0.0:
            # (A nanosecond either side: a breakpoint computed as t and the
            # jump as s(t) may round a few ulps apart.)
            before = argument(a - 1e-9, y[:n])
            after = argument(a + 1e-9, y[:n])
            lifted = [bool(before[j] > 0.0 >= after[j]) for j in range(wheels)]
            counts = [count + jump for count, jump in zip(counts, lifted)]
        solution = solve_ivp(
            rhs,
            (a, b),
            y,
            method="RK45",
            rtol=rtol,
            atol=1e-12,
            max_step=max_step,
            events=[event(j) for j in range(wheels)],
        )
        if solution.status != 0:
            raise RuntimeError(solution.message)
        for j, events in enumerate(solution.t_events):
            # An event at the segment's end is the jump there (the height
            # at t = b is already the one after it), counted from the jump;
            # one at its start, after a jump's lift, is that lift again.
            counts[j] += sum(1 for t in events if t < b - 2e-9 and not (lifted[j] and t - a <= 2e-9))
        y = solution.y[:, -1]
    return counts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--railmodal", default=str(ROOT / "target" / "release" / "railmodal"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--rtol", type=float, default=1e-10)
    parser.add_argument("--max-step", type=float, default=1e-3)
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as directory:
        table = Path(directory) / "table.csv"
        command = [args.railmodal, "study", str(STUDIES / "loads-A-B.ron"), "--jobs", "1", "--output", str(table)]
        ours = []
        for _ in range(args.runs):
            started = time.perf_counter()
            subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            ours.append(time.perf_counter() - started)
        rows = pandas.read_csv(io.StringIO(table.read_text()))

    problems = [problem(y, h) for y, h in configurations()]
    theirs, agree, total = [], 0, 0
    for run in range(args.runs):
        started = time.perf_counter()
        counts = [integrate(*p[:7], p[8], args.rtol, args.max_step) for p in problems]
        theirs.append(time.perf_counter() - started)
        if run == 0:
            for index, (flights, p) in enumerate(zip(counts, problems)):
                for link, count in zip(p[7], flights):
                    expected = int(rows[f"{link}:flights"][index])
                    total += 1
                    agree += count == expected
                    if count != expected:
                        print(f"configuration {index}, {link}: scipy {count} flights, railmodal {expected}")
    ours_median, theirs_median = statistics.median(ours), statistics.median(theirs)
    print(f"railmodal study (6 configurations, whole command): {ours_median:.3f} s")
    print(f"scipy solve_ivp RK45 with events (rtol {args.rtol:g}, max_step {args.max_step:g} s): {theirs_median:.3f} s")
    print(f"ratio: {theirs_median / ours_median:.0f}×; flights per wheel agree in {agree} of {total}")


if __name__ == "__main__":
    main()

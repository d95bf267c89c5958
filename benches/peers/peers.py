#!/usr/bin/env python3
"""Peer timings: railmodal's whole commands against scipy on the same
problem, in one run, so that the ratios hold on a noisy machine.

Not run by CI and not needed by the build; needs numpy and scipy
(`pip install numpy scipy`) and a release build (`cargo build --release`).

    python3 benches/peers/peers.py [--railmodal target/release/railmodal] [--runs 5]

1. respond: the 9-DOF wagon (fixtures/models/wagon.ron) over the wedges of
   case I on a 0.3 ms grid (10^5 samples). scipy.signal.lsim integrates the
   same state-space model (M, B, K, Ke, Be from `railmodal matrices`) on the
   same grid and input (the rail height under every wheel, from railmodal's
   `<link>:height` channels; lsim's linear interpolation of the input is
   exact for a piecewise-linear track), 9 outputs. The script also checks
   that the two agree. railmodal is timed as a process (start-up, parsing,
   the response and writing the file all included); lsim as the call alone.
2. sweep: wagon-B's natural frequencies over k_s, 10^5 steps.
   scipy.linalg.eigh(K0 + k K1, M, eigvals_only=True) per step (no MAC
   tracking, no output) against `railmodal sweep … --output o.csv`
   (tracking and the CSV included).
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np
import scipy.linalg
import scipy.signal

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIXTURES = os.path.join(ROOT, "fixtures")


def run(command):
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def median_time(function, runs):
    return statistics.median(function() for _ in range(runs))


def matrices(railmodal, model):
    text = subprocess.run([railmodal, "matrices", model, "--format", "json"], check=True,
                          capture_output=True, text=True).stdout
    return json.loads(text)


def respond_peer(railmodal, runs, work):
    model = os.path.join(FIXTURES, "models", "wagon.ron")
    with open(os.path.join(FIXTURES, "scenarios", "wedges-I.ron")) as source:
        scenario_text = source.read().replace("step: 0.001", "step: 0.0003")
    scenario = os.path.join(work, "wedges-I-0.3ms.ron")
    with open(scenario, "w") as out:
        out.write(scenario_text)
    heights_csv = os.path.join(work, "heights.csv")
    subprocess.run([railmodal, "respond", model, scenario, "--contact", "linear", "--outputs", "height",
                    "--quiet", "--output", heights_csv], check=True)
    heights = np.loadtxt(heights_csv, delimiter=",", skiprows=1)
    t, h = heights[:, 0], heights[:, 1:]
    m = matrices(railmodal, model)
    M, B, K = (np.array(m[key]) for key in ("mass", "damping", "stiffness"))
    Ke, Be = np.array(m["input_stiffness"]), np.array(m["input_damping"])
    n, r = K.shape[0], Ke.shape[1]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ B]])
    Bs = np.block([[np.zeros((n, 2 * r))], [Minv @ Ke, Minv @ Be]])
    C = np.hstack([np.eye(n), np.zeros((n, n))])
    system = scipy.signal.StateSpace(A, Bs, C, np.zeros((n, 2 * r)))
    rate = np.gradient(h, t, axis=0)
    inputs = np.hstack([h, rate])

    def lsim():
        start = time.perf_counter()
        _, y, _ = scipy.signal.lsim(system, inputs, t)
        lsim.last = y
        return time.perf_counter() - start

    displacement_csv = os.path.join(work, "displacement.csv")
    commands = {
        "displacements, CSV to a file": ["--outputs", "displacement", "--output", displacement_csv],
        "all channels, CSV to a file": ["--output", os.path.join(work, "all.csv")],
        "--summary": ["--summary"],
        "all channels, NPZ": ["--format", "npz", "--output", os.path.join(work, "all.npz")],
    }
    lsim_time = median_time(lsim, runs)
    rows = []
    for name, extra in commands.items():
        command = [railmodal, "respond", model, scenario, "--contact", "linear", "--quiet"] + extra
        rows.append((name, median_time(lambda: run(command), runs)))
    lsim_again = median_time(lsim, runs)
    ours = np.loadtxt(displacement_csv, delimiter=",", skiprows=1)[:, 1 : 1 + lsim.last.shape[1]]
    # lsim interpolates the input linearly between samples, so a wedge's
    # drop (a jump in h) becomes a 0.3 ms ramp: agreement to a fraction of
    # the peak, not to rounding, is what shows the two solve one problem.
    difference = np.max(np.abs(ours - lsim.last)) / np.max(np.abs(ours))
    print(f"respond: wagon, wedges I, {len(t)} samples; scipy.signal.lsim (9 outputs) "
          f"{lsim_time:.3f} s and {lsim_again:.3f} s (before and after); largest difference "
          f"{difference:.1e} of the peak")
    reference = statistics.median([lsim_time, lsim_again])
    for name, seconds in rows:
        print(f"  respond {name:32} {seconds:8.4f} s   {reference / seconds:6.1f}× lsim")

    # Where the time of the file outputs goes, in the same run: the same
    # command into /dev/null (everything but the file system), and the
    # file system alone: the output's bytes put into a file the way
    # railmodal puts them (a temporary file beside it, written and synced
    # along the way, synced, renamed over the old one). A goal below the second figure cannot be
    # met on this machine by any program that writes the same file.
    print("  where the file outputs' time goes:")
    for name, extra in commands.items():
        if "--output" not in extra:
            continue
        path = extra[extra.index("--output") + 1]
        into_null = extra[: extra.index("--output") + 1] + [os.devnull]
        command = [railmodal, "respond", model, scenario, "--contact", "linear", "--quiet"] + into_null
        computing = median_time(lambda: run(command), runs)
        size = os.path.getsize(path)
        filing = median_time(lambda: write_like_railmodal(path, size), runs)
        print(f"    {name:32} into {os.devnull} {computing:7.4f} s; its {size / 1e6:.0f} MB into a "
              f"file alone {filing:7.4f} s (the goal's floor: {reference / filing:5.1f}× lsim)")


def write_like_railmodal(path, size):
    """Seconds to replace `path` with `size` bytes as railmodal replaces
    an output: a temporary file in the same directory, written in 64 KiB
    writes while a second thread syncs it after every 4 MiB (so that the
    disk's work overlaps the writing), synced, renamed over the old file."""
    block = b"\0" * 65536
    stride = 4 << 20
    start = time.perf_counter()
    temporary = path + ".floor.partial"
    with open(temporary, "wb", buffering=0) as out:
        # A wake-up while one is waiting adds nothing (one sync covers every
        # page written before it), as in railmodal.
        wake = threading.Event()
        done = threading.Event()

        def syncer():
            while True:
                wake.wait()
                wake.clear()
                if done.is_set():
                    return
                os.fdatasync(out.fileno())

        thread = threading.Thread(target=syncer)
        thread.start()
        pending = 0
        for _ in range(size // len(block)):
            out.write(block)
            pending += len(block)
            if pending >= stride:
                pending = 0
                wake.set()
        out.write(block[: size % len(block)])
        done.set()
        wake.set()
        thread.join()
        os.fsync(out.fileno())
    os.replace(temporary, path)
    return time.perf_counter() - start


def sweep_peer(railmodal, runs, work, steps=100_000):
    with open(os.path.join(FIXTURES, "models", "wagon-B.ron")) as source:
        text = source.read()

    def with_ks(value):
        path = os.path.join(work, f"wagon-B-{value}.ron")
        with open(path, "w") as out:
            out.write(re.sub(r'"k_s":\s*[0-9.eE+-]+', f'"k_s": {value!r}', text))
        return np.array(matrices(railmodal, path)["stiffness"]), np.array(matrices(railmodal, path)["mass"])

    # K is linear in k_s: two valid models give both parts.
    (Ka, M), (Kb, _) = with_ks(1.0e6), with_ks(2.0e6)
    K1 = (Kb - Ka) / 1.0e6
    K0 = Ka - 1.0e6 * K1
    values = np.linspace(0.6e6, 2.4e6, steps)
    sample = values[:: max(1, steps // 10_000)]

    def scipy_sweep():
        start = time.perf_counter()
        for k in sample:
            scipy.linalg.eigh(K0 + k * K1, M, eigvals_only=True)
        return (time.perf_counter() - start) * steps / len(sample)

    model = os.path.join(FIXTURES, "models", "wagon-B.ron")
    command = [railmodal, "sweep", model, "--parameter", "k_s", "--from", "6e5", "--to", "2.4e6",
               "--steps", str(steps), "--output", os.path.join(work, "sweep.csv")]
    ours = median_time(lambda: run(command), runs)
    theirs = median_time(scipy_sweep, max(1, runs // 2))
    print(f"sweep: wagon-B over k_s, {steps} steps: scipy eigh {theirs:.3f} s (extrapolated from "
          f"{len(sample)} steps), railmodal sweep {ours:.3f} s: {theirs / ours:.1f}× eigh")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--railmodal", default=os.path.join(ROOT, "target", "release", "railmodal"))
    parser.add_argument("--runs", type=int, default=5)
    arguments = parser.parse_args()
    if not os.path.exists(arguments.railmodal):
        sys.exit(f"{arguments.railmodal} does not exist: run `cargo build --release` first")
    with tempfile.TemporaryDirectory() as work:
        respond_peer(arguments.railmodal, arguments.runs, work)
        sweep_peer(arguments.railmodal, arguments.runs, work)


if __name__ == "__main__":
    main()

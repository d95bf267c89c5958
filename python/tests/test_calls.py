"""How the calls behave as Python calls: refusals raise the right class
with the command line's text, long calls release the interpreter and stop
on Ctrl-C, and results do not copy their arrays more than once."""

import _thread
import pathlib
import signal
import threading
import time

import numpy as np
import pytest

import railmodal

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODELS = ROOT / "fixtures" / "models"
SCENARIOS = ROOT / "fixtures" / "scenarios"


@pytest.fixture(scope="module")
def wagon():
    return railmodal.Model.load(MODELS / "wagon-damped.ron")


@pytest.fixture(scope="module")
def wedges(wagon):
    return railmodal.Scenario.load(SCENARIOS / "wedges-III.ron", wagon)


def test_an_unknown_channel_is_a_request_error_with_the_command_lines_help(wagon, wedges):
    with pytest.raises(railmodal.RequestError) as raised:
        wagon.respond(wedges, outputs=["body.bounce", "body.bouncee"])
    error = raised.value
    assert isinstance(error, ValueError)
    assert str(error).startswith("outputs `body.bouncee` is neither a channel group nor a channel\n  = help: groups: all,")
    assert error.help.startswith("groups: all, displacement")


def test_a_motion_no_spring_holds_is_a_numerical_error_located_at_its_body():
    # The quarter plate rolling too, on its two left springs only (both at
    # y = 0.2 m): bounce with the opposite roll deflects neither.
    text = (MODELS / "quarter.ron").read_text().replace("dofs: [Bounce]", "dofs: [Bounce, Roll, Pitch]")
    text = "\n".join(line for line in text.splitlines() if "k3" not in line and "k4" not in line)
    model = railmodal.Model.from_ron(text, name="free-roll.ron")
    with pytest.raises(railmodal.NumericalError) as raised:
        model.static()
    message = str(raised.value)
    assert isinstance(raised.value, ArithmeticError)
    assert "--> free-roll.ron:" in message, message
    assert "help: attach a spring that this motion deflects" in message, message


def test_bad_arguments_are_refused_before_any_work(wagon, wedges):
    with pytest.raises(ValueError, match='contact="sideways": give "one-sided" or "linear"'):
        wagon.respond(wedges, contact="sideways")
    # Every word keyword is the library's `FromStr`, with every choice named.
    with pytest.raises(ValueError, match='method="euler": give "rk45" or "newmark"'):
        wagon.verify(wedges, method="euler")
    with pytest.raises(ValueError, match='track="both": give "in-phase", "antiphase", "left" or "right"'):
        wagon.frf("body.bounce", [1.0], track="both", speed=10.0)
    with pytest.raises(railmodal.RequestError, match="not a time"):
        wagon.respond(wedges, at=[-1.0])
    # Regression: Python users read the command line's `--speed -3`.
    with pytest.raises(railmodal.RequestError, match="^speed -3 is not a speed"):
        wagon.frf("body.bounce", [1.0], track="left", speed=-3.0)
    with pytest.raises(TypeError, match="either input=LINK, or track=KIND and speed=V"):
        wagon.frf("body.bounce", [1.0])
    # The library's own rule (no pre-check of Python's): finite, ≥ 0.
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(railmodal.RequestError, match="is not finite and ≥ 0"):
            wagon.frf("body.bounce", [1.0, bad], input="primary-11L")
    with pytest.raises(railmodal.RequestError, match="not a finite number"):
        wagon.sweep("k_s", [1e5, float("nan")])
    with pytest.raises(railmodal.RequestError, match="`k_x` is not a parameter"):
        wagon.sweep("k_x", [1e5])


def test_a_response_shares_one_array_among_its_channels(wagon, wedges):
    response = wagon.respond(wedges, outputs="displacement")
    assert response.values.flags.f_contiguous
    for name in response:
        column = response[name]
        assert np.shares_memory(column, response.values), name
        assert column.flags.c_contiguous, name


def test_a_long_call_lets_other_threads_run(wagon, wedges):
    ticks = []
    running = threading.Event()
    done = threading.Event()

    def count():
        running.set()
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    running.wait()
    start = time.perf_counter()
    wagon.verify(wedges, method="newmark")
    end = time.perf_counter()
    done.set()
    thread.join()
    during = [tick for tick in ticks if start < tick < end]
    # A thread blocked on the interpreter would tick at most a few times
    # (each switch interval is 5 ms); released, it ticks every millisecond.
    assert end - start > 0.05, "the call is too short to tell"
    assert len(during) > 0.3 * (end - start) / 0.001, (len(during), end - start)


def test_ctrl_c_stops_a_long_sweep_at_once(wagon):
    values = np.linspace(2e5, 3e6, 2_000_000)  # about a minute of work
    timer = threading.Timer(0.3, _thread.interrupt_main)
    # A process started in the background by a non-interactive shell
    # (`./test &`) inherits SIGINT ignored, and then Python installs no
    # handler and interrupt_main does nothing: the sweep ran to its end.
    # Regression: a fresh clone's suite run that way hung here.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        start = time.perf_counter()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            wagon.sweep("k_s", values)
        elapsed = time.perf_counter() - start
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    assert elapsed < 2.0, f"the interrupt took {elapsed:.2f} s to arrive"


def test_the_tables_become_dataframes_with_the_arrays_values(wagon, wedges):
    pandas = pytest.importorskip("pandas")
    modes = wagon.modes()
    table = modes.to_pandas()
    assert list(table.index) == list(range(1, 10)) and table.index.name == "mode"
    assert np.array_equal(table["frequency_hz"], modes.frequencies_hz)
    assert np.array_equal(table["share_body.bounce"], modes.dof_shares[0])
    response = wagon.respond(wedges, outputs="body.bounce,body.roll", wheels=False)
    frame = response.to_pandas()
    assert np.array_equal(frame.index, response.t) and list(frame.columns) == ["body.bounce", "body.roll"]
    assert np.array_equal(frame["body.roll"], response["body.roll"])
    sweep = wagon.sweep("k_s", [3e5, 6e5, 9e5])
    assert np.array_equal(sweep.to_pandas()["mode1_hz"], sweep.frequencies_hz[:, 0])
    frf = wagon.frf("body.bounce", [1.0, 2.0], input="primary-11L")
    assert np.array_equal(frf.to_pandas()["imaginary"], frf.h.imag)
    assert isinstance(frame, pandas.DataFrame)


def test_damped_modes_come_as_complex_eigenvalues_with_negative_real_parts(wagon):
    modes = wagon.modes()
    eigenvalues = modes.damped_eigenvalues
    assert len(modes.damped) == len(eigenvalues) == 9
    assert np.all(eigenvalues.real < 0) and np.all(eigenvalues.imag > 0)
    # ζ = −Re λ / |λ| for each, and the paired ζ of the undamped table.
    zeta = -eigenvalues.real / np.abs(eigenvalues)
    assert np.allclose(zeta, [mode["damping_ratio"] for mode in modes.damped], rtol=1e-14)
    assert np.allclose(np.sort(modes.damping_ratios), np.sort(zeta), rtol=1e-14)
    undamped = railmodal.Model.load(MODELS / "wagon.ron").modes()
    assert undamped.damped is None and undamped.damped_eigenvalues is None
    assert np.all(np.isnan(undamped.damping_ratios))


def test_a_profile_file_is_read_beside_its_scenario(tmp_path):
    model = railmodal.Model.load(MODELS / "quarter.ron")
    (tmp_path / "profiles").mkdir()
    (tmp_path / "profiles" / "dip.csv").write_text("s,h\n0.0,0.0\n0.2,-0.003\n0.4,0.0\n")
    text = 'Scenario(name: "dip", speed: 0.5, start: -0.5, duration: 2.0, step: 0.01, track: (left: [{}]))'
    (tmp_path / "dip.ron").write_text(text.format('ProfileFile(path: "profiles/dip.csv")'))
    from_file = railmodal.Scenario.load(tmp_path / "dip.ron", model)
    inline = railmodal.Scenario.from_ron(text.format("Profile([(0.0, 0.0), (0.2, -0.003), (0.4, 0.0)])"), model)
    ours, theirs = model.respond(from_file, outputs="plate.bounce"), model.respond(inline, outputs="plate.bounce")
    assert np.array_equal(ours["plate.bounce"], theirs["plate.bounce"]) and np.abs(ours["plate.bounce"]).max() > 1e-4
    (tmp_path / "profiles" / "dip.csv").write_text("s,h\n0.0,0.0\n0.2,oops\n")
    with pytest.raises(railmodal.ModelError) as raised:
        railmodal.Scenario.load(tmp_path / "dip.ron", model)
    error = raised.value
    assert error.file.endswith("dip.csv") and (error.line, error.column) == (3, 5)
    assert "3 | 0.2,oops" in str(error)


def test_a_byte_order_mark_is_read_past(tmp_path):
    path = tmp_path / "bom.ron"
    path.write_bytes(b"\xef\xbb\xbf" + (MODELS / "quarter.ron").read_bytes())
    assert railmodal.Model.load(path).name == "quarter model"

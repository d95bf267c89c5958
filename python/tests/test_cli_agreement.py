"""Every analysis from Python against the command line's JSON for the same
call, on the fixtures: the same keys and the same numbers to the last
digit (both are the one report of ``railmodal-report``; this catches a
conversion that loses, reorders or rounds anything on the way to Python).

The command line is ``$RAILMODAL_BIN``, or the workspace's debug build
(built here with ``cargo build`` if it is missing).
"""

import math
import pathlib

import numpy as np
import pytest

import railmodal

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODELS = ROOT / "fixtures" / "models"
SCENARIOS = ROOT / "fixtures" / "scenarios"
MODEL_STEMS = sorted(path.stem for path in MODELS.glob("*.ron"))


def same(ours, theirs, path="report"):
    """Equal to the last digit: arrays element by element against the JSON
    lists, ``nan`` where the JSON has ``null`` (a repeated root's κ)."""
    if isinstance(ours, np.ndarray):
        theirs = np.array(theirs, dtype=float)  # null → nan
        assert ours.shape == theirs.shape, f"{path}: shape {ours.shape} ≠ {theirs.shape}"
        assert np.array_equal(ours, theirs, equal_nan=True), f"{path} differs"
    elif isinstance(ours, dict):
        assert sorted(ours) == sorted(theirs), f"{path}: keys {sorted(ours)} ≠ {sorted(theirs)}"
        for key in ours:
            same(ours[key], theirs[key], f"{path}.{key}")
    elif isinstance(ours, list):
        assert len(ours) == len(theirs), f"{path}: length"
        for index, (a, b) in enumerate(zip(ours, theirs)):
            same(a, b, f"{path}[{index}]")
    elif isinstance(ours, float) and math.isnan(ours):
        assert theirs is None or math.isnan(theirs), f"{path}: nan ≠ {theirs}"
    else:
        assert ours == theirs and type(ours) is type(theirs), f"{path}: {ours!r} ≠ {theirs!r}"


@pytest.mark.parametrize("stem", MODEL_STEMS)
def test_the_model_analyses_are_the_command_lines(cli, stem):
    path = MODELS / f"{stem}.ron"
    model = railmodal.Model.load(path)
    same(model.check(), cli("check", path, "--format", "json"))
    same(model.static(), cli("static", path, "--format", "json"))
    same(model.matrices(), cli("matrices", path, "--format", "json"))
    same(model.polynomial(residues=True), cli("polynomial", path, "--residues", "--format", "json"))
    modes = model.modes()
    theirs = cli("modes", path, "--format", "json")
    same(modes.report, theirs)
    same(modes.frequencies_hz, [mode["frequency_hz"] for mode in theirs["modes"]])
    same(modes.shapes, np.array([mode["shape"] for mode in theirs["modes"]]).T)
    same(modes.dof_shares, np.array([mode["dof_shares"] for mode in theirs["modes"]]).T)
    assert modes.descriptions == [mode["description"] for mode in theirs["modes"]]


@pytest.mark.parametrize("stem", ["quarter", "planar", "spatial"])
def test_the_formulas_are_the_command_lines(cli, stem):
    path = MODELS / f"{stem}.ron"
    model = railmodal.Model.load(path)
    same(
        model.matrices(symbolic=True, normalised=True),
        cli("matrices", path, "--symbolic", "--normalised", "--format", "json"),
    )
    same(model.polynomial(symbolic=True), cli("polynomial", path, "--symbolic", "--format", "json"))


@pytest.mark.parametrize(
    ("stem", "scenario", "contact"),
    [
        ("wagon-damped", "wedges-III", "one-sided"),
        ("wagon", "wedges-I", "linear"),
        ("wagon-B", "wedges-IV", "one-sided"),
        ("spatial", "plate-wedge", "one-sided"),
    ],
)
def test_a_response_is_the_command_lines(cli, stem, scenario, contact):
    model = railmodal.Model.load(MODELS / f"{stem}.ron")
    run = railmodal.Scenario.load(SCENARIOS / f"{scenario}.ron", model)
    outputs = "displacement,force,rise" if contact == "one-sided" else "displacement,force"
    response = model.respond(run, outputs=outputs.split(","), contact=contact)
    theirs = cli(
        "respond", MODELS / f"{stem}.ron", SCENARIOS / f"{scenario}.ron",
        "--outputs", outputs, "--contact", contact, "--format", "json", "--quiet",
    )
    same(response.t, theirs["t"])
    assert response.names == [channel["name"] for channel in theirs["channels"]]
    for channel in theirs["channels"]:
        same(response[channel["name"]], channel["values"], channel["name"])
        assert response.units[channel["name"]] == channel["unit"]
        assert response.measures[channel["name"]] == channel["measure"]
    same(response.summary, theirs["summary"])
    summary = cli(
        "respond", MODELS / f"{stem}.ron", SCENARIOS / f"{scenario}.ron",
        "--outputs", outputs, "--contact", contact, "--format", "json", "--summary",
    )
    same(model.respond(run, outputs=outputs, contact=contact, extremes=True).summary, summary)


def test_responses_at_instants_are_the_command_lines(cli):
    model = railmodal.Model.load(MODELS / "wagon.ron")
    run = railmodal.Scenario.load(SCENARIOS / "wedges-I.ron", model)
    response = model.respond(run, outputs="body.bounce,body.pitch:acceleration", at=[0.5, "0.6-", 1.25])
    theirs = cli(
        "respond", MODELS / "wagon.ron", SCENARIOS / "wedges-I.ron",
        "--outputs", "body.bounce,body.pitch:acceleration", "--at", "0.5,0.6-,1.25", "--format", "json",
    )
    same(response.t, theirs["t"])
    assert response.limits == theirs["limit"] == ["at", "before", "at"]
    for channel in theirs["channels"]:
        same(response[channel["name"]], channel["values"], channel["name"])


@pytest.mark.parametrize(
    "source",
    [["--input", "primary-21R"], ["--track", "antiphase", "--speed", "22.5"], ["--track", "left", "--speed", "5"]],
)
def test_a_frequency_response_is_the_command_lines(cli, source):
    path = MODELS / "wagon-damped.ron"
    theirs = cli("frf", path, *source, "--output", "bogie-2.pitch:acceleration", "--from", "0.5", "--to", "25",
                 "--points", "40", "--log", "--format", "json")
    model = railmodal.Model.load(path)
    keywords = {"input": source[1]} if source[0] == "--input" else {"track": source[1], "speed": float(source[3])}
    ours = model.frf("bogie-2.pitch:acceleration", theirs["frequency_hz"], **keywords)
    same(ours.report, theirs)
    same(ours.h.real, theirs["real"])
    same(ours.magnitude, theirs["magnitude"])


def test_a_sweep_is_the_command_lines(cli):
    path = MODELS / "wagon-C.ron"
    theirs = cli("sweep", path, "--parameter", "k_s", "--from", "2e5", "--to", "3e6", "--steps", "70", "--format", "json")
    sweep = railmodal.Model.load(path).sweep("k_s", np.array(theirs["values"]))
    same(sweep.values, theirs["values"])
    same(sweep.frequencies_hz, np.array(theirs["frequencies_hz"]).T)


@pytest.mark.parametrize(("method", "contact"), [("rk45", "one-sided"), ("newmark", "linear")])
def test_a_verification_is_the_command_lines(cli, method, contact):
    ours = railmodal.Model.load(MODELS / "planar.ron").verify(
        railmodal.Scenario.load(SCENARIOS / "plate-wedge.ron", railmodal.Model.load(MODELS / "planar.ron")),
        method=method,
        contact=contact,
    )
    theirs = cli("verify", MODELS / "planar.ron", SCENARIOS / "plate-wedge.ron", "--method", method,
                 "--contact", contact, "--format", "json")
    # The stepper's wall time is the one figure that is not a result.
    del ours["statistics"]["seconds"], theirs["statistics"]["seconds"]
    same(ours, theirs)
    assert ours["passed"] is True


def test_the_format_pages_npz_example_reads_the_command_lines_archive(cli, tmp_path, monkeypatch):
    """docs/format.md's lines that load an .npz into pandas, on a file the
    command line wrote."""
    pytest.importorskip("pandas")
    cli("respond", MODELS / "wagon.ron", SCENARIOS / "wedges-I.ron", "--format", "npz",
        "--output", tmp_path / "run.npz", "--quiet", expect_json=False)
    page = (ROOT / "docs" / "format.md").read_text()
    (example,) = [block for block in page.split("```python\n")[1:]]
    example = example.split("```")[0]
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile("\n".join(line[2:] for line in example.splitlines()), "docs/format.md", "exec"), namespace)
    assert namespace["frame"].shape == (30001, len(namespace["units"]))
    assert namespace["units"]["primary-11L:height"] == "m"
    assert np.array_equal(namespace["frame"]["body.bounce"].to_numpy(), railmodal.Model.load(MODELS / "wagon.ron").respond(
        railmodal.Scenario.load(SCENARIOS / "wedges-I.ron", railmodal.Model.load(MODELS / "wagon.ron")), outputs="body.bounce", wheels=False)["body.bounce"])


def test_compare_and_fit_are_the_command_lines(cli, tmp_path):
    path = MODELS / "wagon-damped.ron"
    model = railmodal.Model.load(path)
    run = railmodal.Scenario.load(SCENARIOS / "wedges-III.ron", model)
    truth = model.with_parameters(k_s=1.4e6)
    times = np.arange(0, 301) * 0.02
    response = truth.respond(run, outputs=["body.bounce", "primary-11L:deflection"], contact="linear", at=list(times), wheels=False)
    record = {"t": response.t, **response.channels}
    csv = tmp_path / "measured.csv"
    rows = np.column_stack([response.t] + [response[name] for name in response.names])
    csv.write_text("t," + ",".join(response.names) + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n")
    theirs = cli("compare", path, SCENARIOS / "wedges-III.ron", csv, "--contact", "linear", "--format", "json")
    same(model.compare(run, csv, contact="linear"), theirs)
    from_arrays = model.compare(run, record, contact="linear")
    assert [c["rms_error"] for c in from_arrays["channels"]] == [c["rms_error"] for c in theirs["channels"]]
    # Regression: a pandas DataFrame, which docs/python.md offers, was
    # refused; indexed by `t` (as Response.to_pandas() makes it) or with a
    # `t` column.
    import pandas

    for frame in (response.to_pandas(), response.to_pandas().reset_index()):
        from_frame = model.compare(run, frame, contact="linear")
        assert [c["rms_error"] for c in from_frame["channels"]] == [c["rms_error"] for c in theirs["channels"]]
    assert isinstance(response.to_pandas(), pandas.DataFrame)
    fitted = model.fit(run, csv, {"k_s": (1e5, 5e6)}, contact="linear")
    theirs = cli("fit", path, SCENARIOS / "wedges-III.ron", csv, "--contact", "linear", "--parameter", "k_s=1e5..5e6",
                 "--format", "json")
    fitted["measured"] = theirs["measured"] = "same record"
    same(fitted, theirs)
    assert abs(fitted["parameters"][0]["value"] / 1.4e6 - 1) < 1e-9


def test_fit_and_compare_take_the_clock_as_the_command_lines(cli, tmp_path):
    """`align=True` / `offset=τ` are `--align` / `--offset T`, and giving
    both is refused as the command line refuses it."""
    path = MODELS / "wagon-damped.ron"
    model = railmodal.Model.load(path)
    run = railmodal.Scenario.load(SCENARIOS / "wedges-III.ron", model)
    times = np.arange(25, 301) * 0.02
    response = model.with_parameters(k_s=1.3e6).respond(
        run, outputs=["body.bounce", "secondary-2R:force"], contact="linear", at=list(times), wheels=False)
    csv = tmp_path / "late.csv"
    rows = np.column_stack([response.t - 0.1] + [response[name] for name in response.names])
    csv.write_text("t," + ",".join(response.names) + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n")
    ours = model.fit(run, csv, ["k_s"], contact="linear", align=True)
    theirs = cli("fit", path, SCENARIOS / "wedges-III.ron", csv, "--contact", "linear", "--parameter", "k_s",
                 "--align", "--format", "json")
    ours["measured"] = theirs["measured"] = "same record"
    same(ours, theirs)
    assert abs(ours["time_offset"] - 0.1) < 1e-9
    fixed = model.compare(run, csv, contact="linear", offset=0.1)
    assert fixed["time_offset"] == 0.1
    with pytest.raises(ValueError, match="not both"):
        model.fit(run, csv, ["k_s"], contact="linear", align=True, offset=0.1)


def test_a_map_reads_columns_as_channels_as_the_command_line_does(cli, tmp_path):
    """`map={"A": "B"}` is `--map A=B`: all at once, so a swap is a swap."""
    path = MODELS / "wagon-damped.ron"
    model = railmodal.Model.load(path)
    run = railmodal.Scenario.load(SCENARIOS / "wedges-III.ron", model)
    times = np.arange(0, 101) * 0.05
    response = model.respond(run, outputs=["body.bounce", "body.roll"], contact="linear", at=list(times), wheels=False)
    csv = tmp_path / "swapped.csv"
    rows = np.column_stack([response.t, response["body.roll"], response["body.bounce"]])
    csv.write_text("t,body.bounce,body.roll\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n")
    swap = {"body.bounce": "body.roll", "body.roll": "body.bounce"}
    ours = model.compare(run, csv, contact="linear", map=swap)
    theirs = cli("compare", path, SCENARIOS / "wedges-III.ron", csv, "--contact", "linear", "--map",
                 "body.bounce=body.roll", "--map", "body.roll=body.bounce", "--format", "json")
    same(ours, theirs)
    assert all(channel["rms_error"] == 0.0 for channel in ours["channels"])
    with pytest.raises(railmodal.RequestError, match="no column `nothing`"):
        model.compare(run, csv, contact="linear", map={"nothing": "body.bounce"})

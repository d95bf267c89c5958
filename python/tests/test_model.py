"""Loading models and scenarios, their parameters, and their errors.

The expected texts of errors and warnings are what the command line prints
to standard error for the same files (``railmodal check FILE``), copied
here: ``str(ModelError)`` is that text exactly, the final summary line
``error: `FILE` is not valid: N problems`` included.
"""

import math
import pathlib
import subprocess
import warnings

import pytest

import railmodal

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODELS = ROOT / "fixtures" / "models"
SCENARIOS = ROOT / "fixtures" / "scenarios"

MODEL_FILES = sorted(MODELS.glob("*.ron")) + sorted((MODELS / "published").glob("*.ron"))

# Which scenario is meant for which models (crates/catalogue's SCENARIOS).
SCENARIO_MODELS = {
    "wedges-I": ["wagon", "wagon-A", "wagon-B", "wagon-C", "wagon-D"],
    "wedges-II": ["wagon", "wagon-A", "wagon-B", "wagon-C", "wagon-D"],
    "wedges-III": ["wagon", "wagon-A", "wagon-B", "wagon-C", "wagon-D"],
    "wedges-IV": ["wagon", "wagon-A", "wagon-B", "wagon-C", "wagon-D"],
    "plate-wedge": ["quarter", "planar", "spatial"],
    "wedge-drop": ["wagon-B-damped", "wagon-B-damped-wheelsets"],
}

# `railmodal check fixtures/models/wagon.ron --format json`: "parameters".
WAGON_PARAMETERS = {"k_p": 900000.0, "k_s": 1200000.0, "m_b": 9000.0, "m_bogie": 2200.0}

# ... and "dofs".
WAGON_DOFS = [
    "body.bounce",
    "body.roll",
    "body.pitch",
    "bogie-1.bounce",
    "bogie-1.roll",
    "bogie-1.pitch",
    "bogie-2.bounce",
    "bogie-2.roll",
    "bogie-2.pitch",
]

# Two validation problems: a negative mass (line 5, column 51) and an
# unknown body (line 8, column 50).
BROKEN = """\
Model(
    name: "broken plate",
    parameters: { "k": 2000.0 },
    bodies: [
        Body(name: "plate", dofs: [Bounce], mass: -20.0, centre_of_mass: (0.0, 0.0, 0.1)),
    ],
    links: [
        Link(name: "k1", at: (0.35, 0.2), upper: "plaet", lower: Rail(Left), stiffness: "k"),
        Link(name: "k2", at: (-0.35, 0.2), upper: "plate", lower: Rail(Left), stiffness: "k"),
    ],
)
"""

# `railmodal check bad.ron` with BROKEN in bad.ron: its standard error.
BROKEN_CLI = """\
error: mass of body `plate` must be positive, found -20 kg
 --> bad.ron:5:51
  |
5 |         Body(name: "plate", dofs: [Bounce], mass: -20.0, centre_of_mass: (0.0, 0.0, 0.1)),
  |                                                   ^^^^^
  = help: write a number greater than zero

error: unknown body `plaet` (upper body of link `k1`)
 --> bad.ron:8:50
  |
8 |         Link(name: "k1", at: (0.35, 0.2), upper: "plaet", lower: Rail(Left), stiffness: "k"),
  |                                                  ^^^^^^^
  = help: did you mean `plate`?

error: `bad.ron` is not valid: 2 problems
"""

# A misspelt field: one problem, found while parsing (line 4, column 90).
MISSPELT = """\
Model(
    name: "plate",
    bodies: [
        Body(name: "plate", dofs: [Bounce], mass: 20.0, centre_of_mass: (0.0, 0.0, 0.1), heigth: 1.0),
    ],
)
"""

# `railmodal check syntax.ron` with MISSPELT in syntax.ron: its standard error.
MISSPELT_CLI = """\
error: unknown field `heigth` in `Body`
 --> syntax.ron:4:90
  |
4 |         Body(name: "plate", dofs: [Bounce], mass: 20.0, centre_of_mass: (0.0, 0.0, 0.1), heigth: 1.0),
  |                                                                                          ^^^^^^
  = help: `Body` takes the fields `name`, `dofs`, `mass`, `centre_of_mass`, `inertia` and `loads`

error: `syntax.ron` is not valid: 1 problem
"""

# A valid model with a parameter it never uses.
UNUSED = """\
Model(
    name: "plate with a spare parameter",
    parameters: { "k": 2000.0, "spare": 1.0 },
    bodies: [
        Body(name: "plate", dofs: [Bounce], mass: 20.0, centre_of_mass: (0.0, 0.0, 0.1)),
    ],
    links: [
        Link(name: "k1", at: (0.0, 0.0), upper: "plate", lower: Rail(Left), stiffness: "k"),
    ],
)
"""

# `railmodal check warn.ron` with UNUSED in warn.ron: its standard error.
UNUSED_CLI = """\
warning: parameter `spare` is defined but never used
 --> warn.ron:3:32
  |
3 |     parameters: { "k": 2000.0, "spare": 1.0 },
  |                                ^^^^^^^
"""


def cli():
    """The command line's binary if one is built (the newest), else None."""
    built = [ROOT / "target" / profile / "railmodal" for profile in ("release", "debug")]
    built = [path for path in built if path.is_file()]
    return max(built, key=lambda path: path.stat().st_mtime) if built else None


def wagon():
    return railmodal.Model.load(MODELS / "wagon.ron")


@pytest.mark.parametrize("path", MODEL_FILES, ids=lambda path: path.stem)
def test_every_model_fixture_loads_without_warnings(path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model = railmodal.Model.load(path)
    assert model.name
    assert model.file == str(path)
    assert model.dofs
    assert all(isinstance(value, float) and math.isfinite(value) for value in model.parameters.values())


def test_the_fixture_list_is_complete():
    # The plates (3), the wagon and its loads, undamped and damped (10), the
    # same with wheelsets (8), and the published models (2).
    assert len(MODEL_FILES) == 23


@pytest.mark.parametrize(
    "scenario, model",
    [(scenario, model) for scenario, models in SCENARIO_MODELS.items() for model in models],
)
def test_every_scenario_fixture_loads_for_its_models(scenario, model):
    model = railmodal.Model.load(MODELS / f"{model}.ron")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        loaded = railmodal.Scenario.load(str(SCENARIOS / f"{scenario}.ron"), model)
    assert loaded.name
    assert loaded.file == str(SCENARIOS / f"{scenario}.ron")


def test_the_wagon_has_the_parameters_and_dofs_check_reports():
    model = wagon()
    assert model.name == "flat wagon, empty"
    assert model.parameters == WAGON_PARAMETERS
    # In file order.
    assert list(model.parameters) == ["m_b", "m_bogie", "k_s", "k_p"]
    assert model.dofs == WAGON_DOFS


def test_a_model_loads_from_text_with_a_name_for_messages():
    text = (MODELS / "wagon.ron").read_text(encoding="utf-8")
    model = railmodal.Model.from_ron(text)
    assert model.file == "<string>"
    assert model.parameters == WAGON_PARAMETERS
    assert railmodal.Model.from_ron(text, name="wagon.ron").file == "wagon.ron"


def test_the_parameters_dict_is_a_copy():
    model = wagon()
    model.parameters["k_s"] = 0.0
    assert model.parameters == WAGON_PARAMETERS


def test_with_parameters_changes_a_copy_and_leaves_the_original():
    model = wagon()
    stiffer = model.with_parameters(k_s=1.5e6, m_b=12000)
    assert stiffer.parameters == {**WAGON_PARAMETERS, "k_s": 1.5e6, "m_b": 12000.0}
    assert model.parameters == WAGON_PARAMETERS
    assert stiffer.name == model.name
    assert stiffer.file == model.file
    assert stiffer.dofs == model.dofs
    assert model.with_parameters().parameters == WAGON_PARAMETERS


def test_with_parameters_names_every_unknown_name_with_the_one_did_you_mean():
    model = wagon()
    with pytest.raises(railmodal.ModelError) as raised:
        model.with_parameters(k_z=1.5e6, stiffness=2.0, k_s=1.4e6)
    messages = [(problem.message, problem.help) for problem in raised.value.errors]
    assert messages[0] == ("unknown parameter `k_z`", "did you mean `k_s`?")
    assert messages[1][0] == "unknown parameter `stiffness`"
    assert messages[1][1].startswith("the parameters are: ")
    assert len(messages) == 2
    assert model.parameters == WAGON_PARAMETERS


def test_a_broken_model_raises_model_error_with_the_cli_text():
    with pytest.raises(railmodal.ModelError) as raised:
        railmodal.Model.from_ron(BROKEN, name="bad.ron")
    error = raised.value
    assert isinstance(error, ValueError)
    assert str(error) == BROKEN_CLI
    assert (error.file, error.line, error.column) == ("bad.ron", 5, 51)
    assert error.help == "write a number greater than zero"
    assert [(problem.line, problem.column) for problem in error.errors] == [(5, 51), (8, 50)]
    second = error.errors[1]
    assert second.file == "bad.ron"
    assert second.message == "unknown body `plaet` (upper body of link `k1`)"
    assert second.help == "did you mean `plate`?"


def test_a_parse_error_is_located_too():
    with pytest.raises(railmodal.ModelError) as raised:
        railmodal.Model.from_ron(MISSPELT, name="syntax.ron")
    error = raised.value
    assert str(error) == MISSPELT_CLI
    assert (error.line, error.column) == (4, 90)
    assert len(error.errors) == 1
    assert error.errors[0].message == "unknown field `heigth` in `Body`"


@pytest.mark.parametrize(
    "name, text, expected",
    [("bad.ron", BROKEN, BROKEN_CLI), ("syntax.ron", MISSPELT, MISSPELT_CLI), ("warn.ron", UNUSED, UNUSED_CLI)],
)
def test_the_expected_texts_are_what_the_built_cli_prints(tmp_path, name, text, expected):
    binary = cli()
    if binary is None:
        pytest.skip("no railmodal binary built in target/ (cargo build --release)")
    (tmp_path / name).write_text(text, encoding="utf-8")
    run = subprocess.run([str(binary), "check", name], cwd=tmp_path, capture_output=True, text=True)
    assert run.stderr == expected


def test_a_file_that_fails_names_its_path(tmp_path):
    path = tmp_path / "bad.ron"
    path.write_text(BROKEN, encoding="utf-8")
    with pytest.raises(railmodal.ModelError) as raised:
        railmodal.Model.load(path)
    assert raised.value.file == str(path)
    assert str(raised.value) == BROKEN_CLI.replace("bad.ron", str(path))


def test_a_missing_file_raises_file_not_found(tmp_path):
    path = tmp_path / "missing.ron"
    with pytest.raises(FileNotFoundError) as raised:
        railmodal.Model.load(path)
    assert raised.value.filename == str(path)


def test_a_file_that_is_not_utf8_raises_unicode_decode_error(tmp_path):
    path = tmp_path / "latin1.ron"
    path.write_bytes(UNUSED.replace("spare", "sp\xe4re").encode("latin-1"))
    with pytest.raises(UnicodeDecodeError):
        railmodal.Model.load(path)


def test_warnings_go_to_the_warnings_module():
    with pytest.warns(railmodal.ModelWarning) as caught:
        model = railmodal.Model.from_ron(UNUSED, name="warn.ron")
    assert model.parameters == {"k": 2000.0, "spare": 1.0}
    assert len(caught) == 1
    assert str(caught[0].message) == UNUSED_CLI.rstrip()
    assert issubclass(railmodal.ModelWarning, UserWarning)
    # The warning points at the caller's line.
    assert caught[0].filename == __file__


def test_warnings_as_errors_stop_the_load():
    with warnings.catch_warnings():
        warnings.simplefilter("error", railmodal.ModelWarning)
        with pytest.raises(railmodal.ModelWarning):
            railmodal.Model.from_ron(UNUSED, name="warn.ron")


def test_an_unknown_parameter_raises_model_error_with_a_suggestion():
    model = wagon()
    with pytest.raises(railmodal.ModelError) as raised:
        model.with_parameters(k_z=1.0, k_s=2.0e6, mass=1.0)
    error = raised.value
    assert error.file == str(MODELS / "wagon.ron")
    assert (error.line, error.column) == (None, None)
    assert [problem.message for problem in error.errors] == [
        "unknown parameter `k_z`",
        "unknown parameter `mass`",
    ]
    assert error.help == "did you mean `k_s`?"
    assert error.errors[1].help == "the parameters are: `m_b`, `m_bogie`, `k_s`, `k_p`"
    assert str(error) == (
        f"error: {error.file}: unknown parameter `k_z`\n"
        "  = help: did you mean `k_s`?\n"
        "\n"
        f"error: {error.file}: unknown parameter `mass`\n"
        "  = help: the parameters are: `m_b`, `m_bogie`, `k_s`, `k_p`\n"
    )
    assert model.parameters == WAGON_PARAMETERS


@pytest.mark.parametrize(
    "values, message",
    [
        ({"k_s": -1.0}, "with k_s = -1: stiffness of link `secondary-1L` must not be negative, found -1 N/m"),
        ({"m_b": 0.0}, "with m_b = 0: mass of body `body` must be positive, found 0 kg"),
        ({"k_p": math.inf}, "with k_p = inf: parameter `k_p` is inf, not a finite number"),
    ],
)
def test_an_invalid_value_raises_model_error(values, message):
    model = wagon()
    with pytest.raises(railmodal.ModelError) as raised:
        model.with_parameters(**values)
    error = raised.value
    assert [problem.message for problem in error.errors] == [message]
    assert error.line is None and error.help
    assert str(error).startswith(f"error: {error.file}: {message}\n  = help: ")
    assert model.parameters == WAGON_PARAMETERS


def test_a_value_that_is_not_a_number_raises_type_error():
    with pytest.raises(TypeError):
        wagon().with_parameters(k_s="stiff")


def test_a_broken_scenario_raises_model_error():
    model = railmodal.Model.load(MODELS / "quarter.ron")
    text = (SCENARIOS / "plate-wedge.ron").read_text(encoding="utf-8").replace("speed: 0.5", "speed: -0.5")
    with pytest.raises(railmodal.ModelError) as raised:
        railmodal.Scenario.from_ron(text, model, name="run.ron")
    error = raised.value
    assert error.file == "run.ron"
    assert error.line == text.splitlines().index("    speed: -0.5,") + 1
    assert str(error).endswith("error: `run.ron` is not valid: 1 problem\n")


def test_a_scenario_names_its_numbers_as_the_command_line_reads_them():
    model = railmodal.Model.load(MODELS / "quarter.ron")
    written = (SCENARIOS / "plate-wedge.ron").read_text(encoding="utf-8")
    named = written.replace("speed: 0.5,", 'parameters: { "v": 0.5 },\n    speed: "v",')
    scenario = railmodal.Scenario.from_ron(named, model, name="named.ron")
    assert scenario.parameters == {"v": 0.5}
    assert railmodal.Scenario.from_ron(written, model).parameters == {}
    # The same response as the scenario with the number written out.
    same = model.respond(scenario, at=[0.7, 1.0])
    other = model.respond(railmodal.Scenario.from_ron(written, model), at=[0.7, 1.0])
    assert same.values.tolist() == other.values.tolist()
    with pytest.raises(railmodal.ModelError) as raised:
        railmodal.Scenario.from_ron(named.replace('speed: "v"', 'speed: "vv"'), model, name="named.ron")
    assert raised.value.errors[0].message == "unknown parameter `vv`"
    assert raised.value.errors[0].help == "did you mean `v`?"


def test_a_scenario_over_a_rail_no_link_stands_on_warns():
    model = railmodal.Model.from_ron(UNUSED.replace(', "spare": 1.0', ""), name="left-only.ron")
    text = (SCENARIOS / "plate-wedge.ron").read_text(encoding="utf-8").replace("left:", "right:")
    with pytest.warns(railmodal.ModelWarning, match="the right rail has a profile but no link"):
        scenario = railmodal.Scenario.from_ron(text, model)
    assert scenario.name == "plate over a left wedge"
    assert scenario.file == "<string>"


def test_the_exception_classes():
    assert issubclass(railmodal.ModelError, ValueError)
    assert issubclass(railmodal.NumericalError, ArithmeticError)
    assert issubclass(railmodal.ModelWarning, UserWarning)
    for cls in (railmodal.ModelError, railmodal.NumericalError, railmodal.ModelWarning):
        assert cls.__module__ == "railmodal"
        assert cls.__doc__
    # One made in Python has the attributes, empty.
    made = railmodal.ModelError("by hand")
    assert (made.file, made.line, made.column, made.help) == (None, None, None, None)
    assert len(made.errors) == 0
    assert str(made) == "by hand"


def test_the_classes_cannot_be_made_directly():
    with pytest.raises(TypeError):
        railmodal.Model()
    with pytest.raises(TypeError):
        railmodal.Scenario()


def test_reprs_and_docstrings():
    model = wagon()
    assert repr(model).startswith('<railmodal.Model "flat wagon, empty" from ')
    assert railmodal.Model.__module__ == "railmodal"
    for item in (
        railmodal.Model,
        railmodal.Model.load,
        railmodal.Model.from_ron,
        railmodal.Model.with_parameters,
        railmodal.Model.parameters,
        railmodal.Model.dofs,
        railmodal.Scenario,
        railmodal.Scenario.load,
        railmodal.Problem,
    ):
        assert item.__doc__, item
    assert railmodal.__version__ == "0.1.0"

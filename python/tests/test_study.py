"""``railmodal.Study``: the command line's table as a DataFrame, bit for bit;
pickled to workers and partitioned onto a Dask cluster, the same rows."""

import io
import os
import pathlib
import pickle
import subprocess

import numpy as np
import pandas
import pytest

import railmodal

ROOT = pathlib.Path(__file__).resolve().parents[2]


def study_text(samples: int) -> str:
    """The quarter car over the plate wedge: a Sobol draw of its stiffness
    and damping, with limits (text, flag and empty cells all appear)."""
    model = ROOT / "fixtures" / "models" / "quarter.ron"
    scenario = ROOT / "fixtures" / "scenarios" / "plate-wedge.ron"
    return (
        f'Study(name: "q", model: "{model}", scenario: "{scenario}",\n'
        '  factors: [Factor(name: "k", values: Range(from: 1000.0, to: 3000.0)),\n'
        '            Factor(name: "b", values: Range(from: 0.0, to: 30.0))],\n'
        f"  design: Random(samples: {samples}, seed: 4, method: Sobol),\n"
        "  limits: (unloading: 0.5, rise: 0.005))\n"
    )


@pytest.fixture(scope="module")
def study_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("study") / "q.ron"
    path.write_text(study_text(24))
    return path


def assert_same_table(ours: pandas.DataFrame, theirs: pandas.DataFrame) -> None:
    assert list(ours.columns) == list(theirs.columns)
    assert len(ours) == len(theirs)
    for name in ours.columns:
        a, b = ours[name], theirs[name]
        if a.dtype == float:
            assert np.array_equal(a.to_numpy(), b.to_numpy(dtype=float), equal_nan=True), name
        else:
            assert [None if pandas.isna(x) else x for x in a] == [None if pandas.isna(x) else x for x in b], name


def test_a_study_is_the_command_lines_table_to_the_last_digit(study_file, cli):
    study = railmodal.Study.load(study_file)
    assert len(study) == 24 and study.name == "q"
    frame = study.run(jobs=2)
    printed = cli("study", study_file, expect_json=False)
    table = pandas.read_csv(io.StringIO(printed), keep_default_na=False, na_values=[""])
    assert list(frame.columns) == study.columns == list(table.columns)
    assert frame["run"].dtype == np.int64 and list(frame["run"]) == list(range(24))
    assert frame["k1:flights"].dtype == np.int64
    assert set(frame["status"]) == {"ok"}
    # read_csv parses floats correctly rounded: the CLI's shortest
    # round-trip text reads back as the same double.
    assert_same_table(frame, table)


def test_a_pickled_study_and_its_partitions_give_the_same_rows(study_file):
    study = railmodal.Study.load(study_file)
    whole = study.run(jobs=1)
    again = pickle.loads(pickle.dumps(study))
    assert again.columns == study.columns and len(again) == len(study)
    assert_same_table(again.run(jobs=2), whole)
    parts = study.partitions(5)
    assert parts[0][0] == 0 and parts[-1][1] == 24
    assert all(a[1] == b[0] for a, b in zip(parts, parts[1:]))
    pieces = pandas.concat([study.run(start=a, end=b) for a, b in parts], ignore_index=True)
    assert_same_table(pieces, whole)


def test_a_study_runs_on_a_dask_cluster_to_the_same_rows(study_file):
    dask = pytest.importorskip("dask")
    dask_dataframe = pytest.importorskip("dask.dataframe")
    distributed = pytest.importorskip("distributed")
    study = railmodal.Study.load(study_file)
    whole = study.run(jobs=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster):
            parts = [dask.delayed(study.run)(jobs=1, start=a, end=b) for a, b in study.partitions(4)]
            frame = dask_dataframe.from_delayed(parts, meta=whole.iloc[:0]).compute()
    assert_same_table(frame.reset_index(drop=True), whole)


def test_a_factor_naming_nothing_is_a_located_model_error(tmp_path):
    path = tmp_path / "bad.ron"
    path.write_text(study_text(4).replace('name: "k"', 'name: "kk"'))
    with pytest.raises(railmodal.ModelError) as raised:
        railmodal.Study.load(path)
    assert "unknown parameter `kk`" in str(raised.value) and "bad.ron:2:" in str(raised.value)


def test_bad_slices_and_jobs_are_value_errors(study_file):
    study = railmodal.Study.load(study_file)
    with pytest.raises(ValueError):
        study.run(start=5, end=2)
    with pytest.raises(ValueError):
        study.run(end=25)
    with pytest.raises(ValueError):
        study.run(jobs=0)
    with pytest.raises(ValueError):
        study.partitions(0)


def test_a_model_and_a_scenario_pickle_with_their_texts(tmp_path):
    """Model and Scenario travel to workers too: a pickle carries the model's
    text with its current parameter values, and the scenario's text, model
    and profiles; the rebuilt pair gives the same response, bit for bit."""
    model = railmodal.Model.load(ROOT / "fixtures" / "models" / "planar.ron").with_parameters(k_front=2500.0)
    (tmp_path / "track.csv").write_text("s,h\n0.0,0.0\n0.5,0.004\n1.0,0.0\n")
    scenario_path = tmp_path / "s.ron"
    scenario_path.write_text(
        'Scenario(name: "p", speed: 0.5, start: -1.0, duration: 4.0, step: 0.01, '
        'track: (left: [ProfileFile(path: "track.csv")], right: []))'
    )
    scenario = railmodal.Scenario.load(scenario_path, model)
    model_again = pickle.loads(pickle.dumps(model))
    assert model_again.parameters == model.parameters and model_again.file == model.file
    (tmp_path / "track.csv").unlink()  # the pickle reads no file
    scenario_again = pickle.loads(pickle.dumps(scenario))
    assert scenario_again.file == scenario.file and scenario_again.name == scenario.name
    first, second = model.respond(scenario), model_again.respond(scenario_again)
    assert first.names == second.names
    assert np.array_equal(first.values, second.values)


def test_a_table_design_travels_with_its_csv(tmp_path, cli):
    """A ``Table`` design: the CSV is read relative to the study file and
    carried by a pickle (a worker reads no file); the rows are the CLI's;
    a problem in the CSV is located there."""
    model = ROOT / "fixtures" / "models" / "quarter.ron"
    scenario = ROOT / "fixtures" / "scenarios" / "plate-wedge.ron"
    (tmp_path / "configs.csv").write_text('k,"b"\n1500,15\n2500,20\n3000,0\n')
    path = tmp_path / "table.ron"
    path.write_text(
        f'Study(name: "t", model: "{model}", scenario: "{scenario}", contact: Linear,\n'
        '  design: Table(path: "configs.csv"))\n'
    )
    study = railmodal.Study.load(path)
    assert len(study) == 3
    frame = study.run(jobs=1)
    assert list(frame["k"]) == [1500.0, 2500.0, 3000.0] and list(frame["b"]) == [15.0, 20.0, 0.0]
    printed = cli("study", path, expect_json=False)
    assert_same_table(frame, pandas.read_csv(io.StringIO(printed), keep_default_na=False, na_values=[""]))
    (tmp_path / "configs.csv").unlink()
    again = pickle.loads(pickle.dumps(study))
    assert_same_table(again.run(jobs=1), frame)
    (tmp_path / "bad.csv").write_text("k\n1500\nfast\n")
    path.write_text(path.read_text().replace("configs.csv", "bad.csv"))
    with pytest.raises(railmodal.ModelError, match="bad.csv:3:1"):
        railmodal.Study.load(path)


def test_a_missing_table_is_refused_in_the_command_lines_words(tmp_path):
    """Regression: Python read a study's table (and a study scenario's
    profiles) on its own and said "No such file or directory (os error 2)"
    where the command line says "No such file or directory"; both now read
    them through one loader."""
    model = ROOT / "fixtures" / "models" / "quarter.ron"
    scenario = ROOT / "fixtures" / "scenarios" / "plate-wedge.ron"
    path = tmp_path / "table.ron"
    path.write_text(
        f'Study(name: "t", model: "{model}", scenario: "{scenario}", contact: Linear,\n'
        '  design: Table(path: "absent.csv"))\n'
    )
    with pytest.raises(railmodal.ModelError) as raised:
        railmodal.Study.load(path)
    done = subprocess.run(
        [os.environ.get("RAILMODAL_BIN", str(ROOT / "target" / "debug" / "railmodal")), "study", str(path)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 2
    for message in (str(raised.value), done.stderr):
        assert "No such file or directory" in message and "os error" not in message, message

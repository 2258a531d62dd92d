"""Bad input raises cti.InputError with the command line's exit-2 message, word for word (a bad
argument named by its keyword, not its flag), and
the key path; no plan raises cti.PlanningError with its exit-3 message."""
from __future__ import annotations

import math

import pytest

import cti


def edited(path, tmp_path, old: str, new: str):
    """A copy of a scenario file with the first `old` replaced by `new`."""
    text = path.read_text()
    assert old in text
    out = tmp_path / "edited.yaml"
    out.write_text(text.replace(old, new, 1))
    return out


def assert_cli_message(cli, path, key: str | None = None):
    """load_scenario raises what `cti plan` prints after "error: ", and plan() raises it too."""
    code, message = cli.error("plan", path)
    assert code == 2
    with pytest.raises(cti.InputError) as e:
        cti.load_scenario(path)
    assert str(e.value) == message
    assert e.value.file == str(path)
    if key is not None:
        assert e.value.key == key
        assert key in str(e.value)
    with pytest.raises(cti.InputError):
        cti.plan(path)
    return e.value


def test_error_types():
    assert issubclass(cti.InputError, ValueError)
    assert issubclass(cti.PlanningError, RuntimeError)
    assert issubclass(cti.CombinationLimitError, cti.PlanningError)


def test_malformed_yaml(cli, magicc_lab_path, tmp_path):
    path = edited(magicc_lab_path, tmp_path, "field: {x_min: 0.0,", "field: {x_min: [0.0,")
    e = assert_cli_message(cli, path)
    assert e.line > 0


def test_nan(cli, magicc_lab_path, tmp_path):
    path = edited(magicc_lab_path, tmp_path, "v_min: 0.0096", "v_min: .nan")
    e = assert_cli_message(cli, path, key="vehicles[0].v_min")
    assert e.line > 0 and "finite" in e.problem


def test_impossible_speeds(cli, magicc_lab_path, tmp_path):
    path = edited(magicc_lab_path, tmp_path, "v_min: 0.0096", "v_min: 0.02")
    assert_cli_message(cli, path, key="vehicles[0].v_min")


def test_unknown_key(cli, magicc_lab_path, tmp_path):
    path = edited(magicc_lab_path, tmp_path, "sensor_range: 0.45", "sensor_rnage: 0.45")
    e = assert_cli_message(cli, path, key="vehicles[0].sensor_rnage")
    assert "sensor_range" in e.problem  # the suggestion


def test_missing_file(cli, tmp_path):
    assert_cli_message(cli, tmp_path / "nowhere.yaml")


def problem_from_dict(d: dict) -> cti.InputError:
    with pytest.raises(cti.InputError) as e:
        cti.scenario_from_dict(d, name="mission")
    assert e.value.file == "mission" and e.value.line is None
    assert str(e.value) == f"mission: {e.value.key}: {e.value.problem}"
    return e.value


@pytest.mark.parametrize(
    "value, file_text",
    [(math.nan, ".nan"), (math.inf, ".inf"), (0.02, "0.02"), (-1.0, "-1.0"), ("fast", "fast")],
)
def test_a_dict_is_checked_as_its_file(cli, magicc_lab, magicc_lab_path, tmp_path, value, file_text):
    d = magicc_lab.to_dict()
    d["vehicles"][0]["v_min"] = value
    e = problem_from_dict(d)
    path = edited(magicc_lab_path, tmp_path, "v_min: 0.0096", f"v_min: {file_text}")
    _, message = cli.error("plan", path)
    assert e.key == "vehicles[0].v_min"
    assert message.endswith(f"{e.key}: {e.problem}")


def test_dict_errors_name_the_key(magicc_lab):
    d = magicc_lab.to_dict()
    del d["field"]["x_max"]
    assert problem_from_dict(d).key == "field.x_max"
    d = magicc_lab.to_dict()
    d["threats"][2]["lethal_radius"] = -0.1
    assert problem_from_dict(d).key == "threats[2].lethal_radius"
    d = magicc_lab.to_dict()
    d["planner"]["kk"] = 3
    e = problem_from_dict(d)
    assert e.key == "planner.kk" and "'k'" in e.problem
    d = magicc_lab.to_dict()
    d["vehicles"][1]["start"] = [50.0, 2.5]
    assert problem_from_dict(d).key == "vehicles[1].start"


def test_values_a_scenario_cannot_hold():
    with pytest.raises(TypeError):
        cti.scenario_from_dict([1, 2])
    with pytest.raises(TypeError, match=r"vehicles\[0\].start"):
        cti.scenario_from_dict({"vehicles": [{"start": object()}]})
    with pytest.raises(TypeError):
        cti.plan(42)


def python_words(message: str, flag: str, argument: str) -> str:
    """The command line's message as Python says it: the keyword argument for the flag."""
    assert message.startswith(flag + ":"), message
    return argument + message[len(flag):]


def test_bad_options_read_as_the_clis(cli, magicc_lab, magicc_lab_path):
    """The same message as the command line's, naming the keyword argument for its flag."""
    for args, kwargs, argument in [
        (["--set", "decoupled.tot_method=golden"], {"options": {"tot_method": "golden"}}, "settings"),
        (["--set", "decoupled.no_such_option=1"], {"options": {"no_such_option": 1}}, "settings"),
        (["--set", "centralized-enum.max_combinations=0"], {"settings": ["centralized-enum.max_combinations=0"]}, "settings"),
        (["--set", "decoupled"], {"settings": ["decoupled"]}, "settings"),
        (["--formulation", "nope"], {"formulation": "nope"}, "formulation"),
    ]:
        code, message = cli.error("plan", magicc_lab_path, *args)
        assert code == 2
        with pytest.raises(cti.InputError) as e:
            cti.plan(magicc_lab, **kwargs)
        assert str(e.value) == python_words(message, args[0], argument)
        assert "--" not in str(e.value).split(":")[0]


def test_bad_simulation_overrides_read_as_the_clis(cli, magicc_lab, magicc_lab_path, tmp_path):
    for args, kwargs in [
        (["--latency", "soon"], {"latency": "soon"}),
        (["--latency", "measured:x"], {"latency": "measured:x"}),
        (["--latency=-1"], {"latency": -1}),
        (["--latency=-1.5"], {"latency": -1.5}),
        (["--speed-scale=-2"], {"speed_scale": -2.0}),
        (["--noise=-0.5"], {"noise": -0.5}),
    ]:
        code, message = cli.error("simulate", magicc_lab_path, "--out", tmp_path / "sim", *args)
        assert code == 2
        with pytest.raises(cti.InputError) as e:
            cti.simulate(magicc_lab, **kwargs)
        flag = args[0].split("=")[0]
        assert str(e.value) == python_words(message, flag, next(iter(kwargs)))
    with pytest.raises(ValueError):
        cti.simulate(magicc_lab, seed=-1)


def test_combination_limit(magicc_lab):
    with pytest.raises(cti.CombinationLimitError) as e:
        cti.plan(magicc_lab, "centralized-enum", options={"max_combinations": 1})
    assert e.value.combinations > e.value.limit == 1


def test_bad_experiment_file(cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nmode: plan\nformulations: [decoupled]\nscenario: nowhere.yaml\n")
    code, message = cli.error("run", bad, "--out", tmp_path / "cli")
    assert code == 2
    with pytest.raises(cti.InputError) as e:
        cti.run_experiment(bad, tmp_path / "py")
    assert str(e.value) == message
    assert not (tmp_path / "py").exists()


def test_probable_mistakes_are_user_warnings(tmp_path):
    """What `cti validate` warns about is a UserWarning with the same text, and stays on the
    scenario; a clean file warns about nothing."""
    path = tmp_path / "degrees.yaml"
    path.write_text(
        "name: degrees\n"
        "field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}\n"
        "threats:\n"
        "  - {id: T1, position: [10, 5], lethal_radius: 1}\n"
        "vehicles:\n"
        "  - {id: A, start: [1, 1], heading: 90, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 9]}\n"
    )
    with pytest.warns(UserWarning, match=r"degrees\.yaml:6: vehicles\[0\]\.heading: 90 rad is more than a full turn"):
        s = cti.load_scenario(path)
    assert len(s.warnings) == 1 and "heading_deg" in s.warnings[0]
    d = s.to_dict()
    d["vehicles"][0]["heading"] = 0.5
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert cti.scenario_from_dict(d).warnings == []

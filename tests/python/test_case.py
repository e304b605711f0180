"""wflab.Case: the CLI's strict validation from Python (a ConfigError naming key, value, allowed)."""
import pytest

import wflab
from conftest import repo, small_case_dict


def test_from_yaml_and_from_dict_give_the_same_case():
    a = wflab.Case.from_yaml(repo("cases", "paper_3x3.yaml"))
    b = wflab.Case.from_dict(a.to_dict())
    assert a == b
    assert (a.nx, a.ny, a.n_turbines, a.dt_s) == (50, 25, 9, 1.0)
    assert a.turbines[0] == pytest.approx((404.8, 1158.4))


def test_from_dict_fills_defaults_and_names_the_case():
    c = wflab.Case.from_dict(small_case_dict())
    assert c.name == "small_three"
    d = small_case_dict()
    del d["name"]
    assert wflab.Case.from_dict(d, source="mine").name == "mine"


def test_a_turbine_of_its_own_size_round_trips_through_the_dict():
    d = small_case_dict()
    d["farm"]["turbines"][1]["diameter_m"] = 150.0
    c = wflab.Case.from_dict(d)
    assert c.turbine_diameters_m[1] == 150.0
    assert c.turbine_diameters_m[0] == c.rotor_diameter_m
    assert wflab.Case.from_dict(c.to_dict()) == c


@pytest.mark.parametrize("change, key, value", [
    (lambda d: d["domain"].update(nx="50"), "domain.nx", "50"),
    (lambda d: d["domain"].update(nxx=50), "domain.nxx", ""),
    (lambda d: d["farm"]["turbines"].append({"x_m": 5000.0, "y_m": 700.0}), "farm.turbines[3].x_m", "5000"),
    (lambda d: d["inflow"].update(u_ms=-8.0), "inflow.u_ms", "-8"),
    (lambda d: d["domain"].pop("ny"), "domain.ny", ""),
    (lambda d: d["farm"]["turbines"][0].update(power_scale=0), "farm.turbines[0].power_scale", "0"),
])
def test_bad_dicts_are_config_errors_naming_key_and_value(change, key, value):
    d = small_case_dict()
    change(d)
    with pytest.raises(wflab.ConfigError) as e:
        wflab.Case.from_dict(d)
    keys = [i["key"] for i in e.value.issues]
    assert key in keys, e.value.issues
    issue = e.value.issues[keys.index(key)]
    assert value in issue["value"]
    assert issue["allowed"]
    assert isinstance(e.value, ValueError)


def test_a_misspelt_key_gets_a_suggestion():
    d = small_case_dict()
    d["domain"]["lenght_x_m"] = d["domain"].pop("length_x_m")
    with pytest.raises(wflab.ConfigError) as e:
        wflab.Case.from_dict(d)
    assert "length_x_m" in str(e.value)


def test_from_yaml_names_a_missing_or_broken_file(tmp_path):
    with pytest.raises(wflab.ConfigError) as e:
        wflab.Case.from_yaml(str(tmp_path / "missing.yaml"))
    assert str(tmp_path / "missing.yaml") in str(e.value)
    bad = tmp_path / "bad.yaml"
    bad.write_text("domain: {nx: [1,\n")
    with pytest.raises(wflab.ConfigError) as e:
        wflab.Case.from_yaml(str(bad))
    assert "line" in str(e.value)


def test_from_dict_refuses_what_is_not_a_dict():
    with pytest.raises(wflab.ConfigError) as e:
        wflab.Case.from_dict([1, 2])
    assert e.value.key == "case"
    with pytest.raises(wflab.ConfigError) as e:
        wflab.Case.from_dict({"domain": {"nx": object()}})
    assert e.value.key == "domain.nx"


def test_equal_cases_have_equal_hashes():
    # Issue 26.5: Case defined __eq__ without __hash__ (unhashable).
    a = wflab.Case.from_yaml(repo("cases", "paper_3x3.yaml"))
    b = wflab.Case.from_dict(a.to_dict())
    assert a == b and hash(a) == hash(b)
    assert len({a, b}) == 1
    c = wflab.Case.from_dict({**a.to_dict(), "name": "other"})
    assert len({a, c}) == 2

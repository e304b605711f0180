"""summary.json as the CLI and Python write it against docs/schemas/run-summary.schema.json
(python/wflab/records.py, with jsonschema): every run kind (CLI closed and open loop, Python, a
perturbed sweep scenario) validates, the schema describes every
key of the typed sections, and a file of another version or with a wrong type is refused by name."""
import copy
import json
import os
import sys

import jsonschema  # noqa: F401  (Debian python3-jsonschema, scripts/install_deps.sh: the full validation)
import numpy as np
import pytest

import wflab
from conftest import read_csv, repo, run_cli, small_case_dict

sys.path.insert(0, repo("python", "wflab"))
import records  # noqa: E402  (the source tree's, as plots.py uses it)



@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """summary.json of a closed-loop run (with perturbations and a controller model), an open-loop
    run and a Python run, each as written."""
    d = tmp_path_factory.mktemp("records")
    case = d / "case.yaml"
    case.write_text(json.dumps(small_case_dict()))  # JSON is YAML
    out = {}
    code, text = run_cli("run", "--case", case, "--controller", "sfo", "--duration", 5, "--out", d / "sfo", "--quiet")
    assert code == 0, text
    out["sfo"] = d / "sfo" / "summary.json"
    code, text = run_cli("run", "--case", case, "--duration", 3, "--out", d / "open", "--quiet")
    assert code == 0, text
    out["open_loop"] = d / "open" / "summary.json"
    wflab.run_closed_loop(wflab.Case.from_dict(small_case_dict()), "greedy", 4, out=str(d / "py"))
    out["python"] = d / "py" / "summary.json"
    # A sweep scenario: power noise and a controller model of its own (robustness.controller_model).
    sweep = d / "sweep.yaml"
    sweep.write_text("base_case: case.yaml\nduration_s: 4\n"
                     "fixed: {controller: greedy, noise.power_rel_sigma: 0.01, noise.seed: 3, mismatch.force_scale_rel: 0.1}\n"
                     "dimensions:\n  inflow.u_ms: [8]\n")
    code, text = run_cli("sweep", sweep, "--out", d / "sweep")
    assert code == 0, text
    [scenario] = [p for p in (d / "sweep").iterdir() if (p / "summary.json").is_file()]
    out["sweep_perturbed"] = scenario / "summary.json"
    return {k: json.loads(v.read_text()) for k, v in out.items()}


@pytest.mark.parametrize("kind", ["sfo", "open_loop", "python", "sweep_perturbed"])
def test_every_written_summary_validates(runs, kind):
    records.check(runs[kind], "run-summary", kind)
    assert runs[kind]["schema_version"] == records.schema("run-summary")["properties"]["schema_version"]["const"]


def test_the_schema_describes_every_key_written(runs):
    s = records.schema("run-summary")
    open_sections = {"case", "run", "controller"}  # case: docs/cases.md; run, controller: + provenance keys
    for kind, doc in runs.items():
        assert set(doc) <= set(s["properties"]), (kind, set(doc) - set(s["properties"]))
        for section, value in doc.items():
            props = s["properties"][section].get("properties")
            if section in open_sections or not isinstance(value, dict) or props is None:
                continue
            if section == "metrics":
                props = {**props, **s["$defs"]["run_metrics"]["properties"]}
            assert set(value) <= set(props), (kind, section, set(value) - set(props))
    assert "metrics" in runs["sfo"] and "metrics" not in runs["open_loop"]
    assert isinstance(runs["sweep_perturbed"]["robustness"]["controller_model"], dict)
    assert runs["sweep_perturbed"]["robustness"]["power_noise_rel_sigma"] == 0.01


@pytest.mark.parametrize("edit, where", [
    (lambda d: d["run"].__setitem__("steps", "5"), "run.steps"),
    (lambda d: d["final"].pop("commands"), "final"),
    (lambda d: d["metrics"]["settling"][0].__setitem__("settled", 1), "metrics.settling[0].settled"),
    (lambda d: d["robustness"].__setitem__("controller_model", "model"), "robustness.controller_model"),
    (lambda d: d["metrics"]["gain_pct_other_windows"].__setitem__("w12", 1.0), "metrics.gain_pct_other_windows"),
])
def test_a_summary_with_a_wrong_key_is_refused_naming_it(runs, edit, where):
    doc = copy.deepcopy(runs["sfo"])
    edit(doc)
    with pytest.raises(records.RecordError, match="^x.json: " + where.replace("[", r"\[").replace("]", r"\]")):
        records.check(doc, "run-summary", "x.json")


@pytest.mark.parametrize("version, says", [(None, "no schema_version"), (0, "schema_version 0"), (2, "schema_version 2")])
def test_an_older_or_unknown_version_is_refused_naming_the_file(runs, version, says):
    doc = copy.deepcopy(runs["sfo"])
    doc.pop("schema_version")
    if version is not None:
        doc["schema_version"] = version
    with pytest.raises(records.RecordError, match=f"old/summary.json: {says}"):
        records.check(doc, "run-summary", "old/summary.json")


def test_the_cli_refuses_an_older_summary_as_a_start_with_the_file_and_version(runs, tmp_path):
    doc = copy.deepcopy(runs["sfo"])
    doc.pop("schema_version")
    (tmp_path / "summary.json").write_text(json.dumps(doc))
    code, text = run_cli("optimize", "--case", repo("cases", "single_turbine_small.yaml"), "--start", tmp_path,
                         "--out", tmp_path / "opt", "--quiet")
    assert code == 2, text
    assert "summary.json: schema_version" in text and "older" in text, text


def test_the_plots_real_time_ratio_is_the_runs(tmp_path):
    """plots.py draws R_k from update_s; its last and largest value are the summary's R_final and
    R_max (harness::real_time_ratio), on a run whose update times vary (AMPC-RTI)."""
    import plots  # noqa: E402  (python/wflab, on sys.path above)
    case = tmp_path / "case.json"
    case.write_text(json.dumps(small_case_dict()))
    code, text = run_cli("run", "--case", case, "--controller", "ampc_rti", "--set", "horizon_steps=5", "--set",
                         "control_horizon_steps=5", "--duration", 8, "--out", tmp_path / "a", "--quiet")
    assert code == 0, text
    run = plots.Run(str(tmp_path / "a"))
    t, r, (r_max, r_final) = run.realtime_ratio()
    # R_k computed here, from the files alone (controllers.md §5): neither the summary's R_max
    # and R_final nor plots.py's curve.
    update_s = read_csv(tmp_path / "a" / "timeseries.csv")["update_s"]
    dt = json.loads((tmp_path / "a" / "summary.json").read_text())["case"]["time"]["dt_s"]
    expected = np.cumsum(update_s) / (np.arange(1, len(update_s) + 1) * dt)
    assert len(r) == 8 and len(set(update_s)) > 1
    assert np.allclose(r, expected, rtol=1e-12, atol=0)  # the curve drawn
    assert r_max == pytest.approx(expected.max(), rel=1e-12)  # the summary's, as plotted
    assert r_final == pytest.approx(expected[-1], rel=1e-12)


def test_records_cli_exit_codes(runs, tmp_path):
    good, bad = tmp_path / "good.json", tmp_path / "bad.json"
    good.write_text(json.dumps(runs["sfo"]))
    bad.write_text(json.dumps({**runs["sfo"], "timing": {}}))
    assert records.main(["run-summary", str(good)]) == 0
    assert records.main(["run-summary", str(good), str(bad)]) == 1
    assert records.main(["nope", str(good)]) == 2


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    """A sweep of three scenarios on the small case, one of which fails at reset (three C'_T for
    three turbines plus one: refused when the farm is known)."""
    d = tmp_path_factory.mktemp("sweep_records")
    (d / "case.yaml").write_text(json.dumps(small_case_dict()))
    (d / "sweep.yaml").write_text("base_case: case.yaml\nduration_s: 4\n"
                                  "dimensions:\n  controller: [greedy, {name: fixed, label: bad, settings: {ct: '1,1,1,1'}}]\n"
                                  "  inflow.u_ms: [8]\n")
    code, text = run_cli("sweep", d / "sweep.yaml", "--out", d / "out", "--no-figures", "--quiet")
    assert code == 3, text  # a failed scenario
    return d / "out"


def test_a_sweeps_results_and_every_row_validate(sweep_dir):
    doc = records.read(str(sweep_dir / "results.json"), "sweep-results")
    version = records.schema("sweep-results")["properties"]["schema_version"]["const"]
    assert doc["schema_version"] == version and doc["scenarios"] == 2 and doc["failed"] == 1
    assert [r["status"] for r in doc["rows"]] == ["ok", "failed"]
    for r in doc["rows"]:  # each row is its folder's row.json (the failed one ran and wrote it too)
        row = json.loads((sweep_dir / r["id"] / "row.json").read_text())
        assert row == r
        records.check({**doc, "rows": [row]}, "sweep-results", r["id"])


@pytest.mark.parametrize("edit, where", [
    (lambda d: d["rows"][0].pop("gain_pct"), "rows[0]"),              # an ok row without its metrics
    (lambda d: d["rows"][1].pop("error"), "rows[1]"),                 # a failed row without its error
    (lambda d: d["rows"][0].__setitem__("status", "done"), "rows[0]"),  # not ok: then a failed row without error
    (lambda d: d["rows"][0].__setitem__("violations_ct", 1.5), "rows[0].violations_ct"),
    (lambda d: d["sweep"].__setitem__("dimensions", "controller"), "sweep.dimensions"),
    (lambda d: d.__setitem__("extra", 1), "(the document)"),
])
def test_a_sweep_result_with_a_wrong_key_is_refused_naming_it(sweep_dir, edit, where):
    doc = json.loads((sweep_dir / "results.json").read_text())
    edit(doc)
    with pytest.raises(records.RecordError, match="^r.json: " + where.replace("[", r"\[").replace("]", r"\]")
                       .replace("(", r"\(").replace(")", r"\)")):
        records.check(doc, "sweep-results", "r.json")


def test_sweep_plots_refuses_a_results_file_of_another_version(sweep_dir, tmp_path):
    import sweep_plots  # noqa: E402  (python/wflab, on sys.path above)
    doc = json.loads((sweep_dir / "results.json").read_text())
    doc["schema_version"] = 0
    (tmp_path / "results.json").write_text(json.dumps(doc))
    assert sweep_plots.main([str(tmp_path)]) == 2


def test_read_run_folder_refuses_a_folder_that_is_not_complete(tmp_path):
    # Issue 26.7: summary.json is a run folder's completion mark (written last, removed first).
    case = tmp_path / "case.json"
    case.write_text(json.dumps(small_case_dict()))
    code, text = run_cli("run", "--case", case, "--duration", 3, "--out", tmp_path / "run", "--quiet")
    assert code == 0, text
    summary = records.read_run_folder(str(tmp_path / "run"))
    assert summary["run"]["steps"] == 3
    # A run that stops in the folder removes the earlier mark before anything else.
    code, text = run_cli("run", "--case", case, "--duration", 20, "--out", tmp_path / "run", "--quiet",
                         "--debug-internal-error-at-step", 4)
    assert code == 5, text
    with pytest.raises(records.RecordError) as e:
        records.read_run_folder(str(tmp_path / "run"))
    assert "not a complete run folder" in str(e.value) and "no summary.json" in str(e.value)
    os.makedirs(tmp_path / "half")
    (tmp_path / "half" / "summary.json").write_text(json.dumps(summary))
    with pytest.raises(records.RecordError) as e:
        records.read_run_folder(str(tmp_path / "half"))
    assert "timeseries.csv is missing" in str(e.value)

"""What a newcomer meets first (issue 29; issue 26 item 11): figures that show what their titles
say, bounds as the user gave them, and a `make bench` that writes only under bench/out/."""
import json
import os
import shutil
import stat
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import pytest  # noqa: E402

import wflab  # noqa: E402
from conftest import repo, run_cli, small_case_dict  # noqa: E402

sys.path.insert(0, repo("python", "wflab"))
import plots  # noqa: E402  (the source tree's, as `wflab plot` runs it)


@pytest.fixture
def captured(monkeypatch):
    """plots.save replaced: the figures drawn, by file name, instead of files."""
    figs = {}
    monkeypatch.setattr(plots, "save", lambda fig, path: figs.__setitem__(os.path.basename(path), fig))
    return figs


def write_case(folder, **changes):
    d = small_case_dict()
    d.update(changes)
    path = os.path.join(folder, "case.yaml")
    with open(path, "w") as f:
        json.dump(d, f)  # JSON is YAML
    return path


def line_style(line):
    return matplotlib.colors.to_hex(line.get_color()), str(line.get_linestyle())


def test_fig2_tells_the_sfo_variants_apart(tmp_path, captured):
    case = write_case(str(tmp_path))
    out = tmp_path / "bench"
    code, text = run_cli("bench", "--case", case, "--out", out, "--spinup", 10, "--only",
                         "greedy,sfo,sfo_step_yaw_3,sfo_wfsim_linear", "--duration-scale", 0.001, "--quiet")
    assert code == 0, text
    plots.fig_bench_power(plots.load_bench(str(out)), str(tmp_path / "fig2_power.png"))
    ax = captured["fig2_power.png"].axes[0]
    styles = {line.get_label(): line_style(line) for line in ax.get_lines()}
    sfo = [k for k in styles if k == "SFO"]
    yaw3 = [k for k in styles if "step yaw 3" in k]
    linear = [k for k in styles if "wfsim linear" in k]
    assert sfo and yaw3 and linear, styles
    drawn = [styles[sfo[0]], styles[yaw3[0]], styles[linear[0]]]
    assert len(set(drawn)) == 3, styles  # three runs, three looks
    assert len({c for c, _ in drawn}) == 3 and len({s for _, s in drawn[1:]}) == 2, styles


def test_power_figure_shows_the_means_its_gain_compares_and_the_inflow(tmp_path, captured):
    case = write_case(str(tmp_path))
    code, text = run_cli("run", "--case", case, "--duration", 30, "--controller", "greedy", "--out", tmp_path / "g")
    assert code == 0, text
    plots.fig_power(plots.Run(str(tmp_path / "g")), "power.png")
    ax = captured["power.png"].axes[0]
    labels = [line.get_label() for line in ax.get_lines()] + [c.get_label() for c in ax.collections]
    assert any("greedy" in k and "same window" in k for k in labels), labels
    assert any("final" in k and "mean of the last 30 s" in k for k in labels), labels
    assert "inflow 8 m/s" in ax.get_title(), ax.get_title()  # a constant inflow is named

    sched = tmp_path / "inflow.csv"
    sched.write_text("t_s,speed_ms,direction_deg\n0,8,0\n10,9,5\n")
    code, text = run_cli("run", "--case", case, "--duration", 20, "--inflow", sched, "--out", tmp_path / "s")
    assert code == 0, text
    plots.fig_power(plots.Run(str(tmp_path / "s")), "power.png")
    ylabels = [a.get_ylabel() for a in captured["power.png"].axes]
    assert "inflow speed [m/s]" in ylabels and "direction [deg]" in ylabels, ylabels


def test_each_turbine_has_its_own_look_and_each_row_a_line_style(tmp_path, captured):
    case = write_case(str(tmp_path))  # T1 alone in the first row, T2 and T3 in the second
    code, text = run_cli("run", "--case", case, "--duration", 5, "--ct", "2,1.5,1", "--out", tmp_path / "r")
    assert code == 0, text
    plots.fig_inputs(plots.Run(str(tmp_path / "r")), "inputs.png")
    lines = captured["inputs.png"].axes[0].get_lines()
    turbines = {line.get_label().split()[0]: line_style(line) for line in lines if line.get_label().startswith("T")}
    assert set(turbines) == {"T1", "T2", "T3"}, turbines
    assert len(set(turbines.values())) == 3, turbines  # each turbine its own look
    assert turbines["T1"][1] != turbines["T2"][1] and turbines["T2"][1] == turbines["T3"][1], turbines  # style: row
    assert turbines["T2"][0] != turbines["T3"][0], turbines  # colour: place in the row


def test_u_field_title_is_centred_over_the_panels_and_the_wind_is_drawn(tmp_path, captured):
    case = write_case(str(tmp_path))
    code, text = run_cli("run", "--case", case, "--duration", 5, "--snapshot-every", 5, "--out", tmp_path / "r")
    assert code == 0, text
    plots.single_run_fields(plots.Run(str(tmp_path / "r")), str(tmp_path))
    fig = captured["u_field.png"]
    panels = [a for a in fig.axes if a.get_label() != "<colorbar>"]
    boxes = [a.get_position() for a in panels]
    centre = 0.5 * (min(b.x0 for b in boxes) + max(b.x1 for b in boxes))
    assert abs(fig._suptitle.get_position()[0] - centre) < 0.01, (fig._suptitle.get_position(), centre)
    texts = [t.get_text() for a in panels for t in a.texts]
    assert sum("wind 8 m/s, +0°" in t for t in texts) == len(panels), texts


def test_bounds_reach_a_python_controller_as_given(small_case):
    seen = {}

    class Hold:
        def reset(self, setup):
            seen.update(yaw_min=setup.yaw_min_deg, yaw_max=setup.yaw_max_deg)

        def update(self, m):
            return 2.0, [0.0] * 3

    wflab.run_closed_loop(small_case, Hold(), 2)
    assert seen == {"yaw_min": -30.0, "yaw_max": 30.0}, seen  # not -29.999999999999996


def _stub(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)
    os.chmod(path, os.stat(path).st_mode | stat.S_IEXEC)


@pytest.mark.parametrize("bench_rc", [0, 3])
def test_make_bench_writes_its_figures_beside_its_results_not_under_docs(tmp_path, bench_rc):
    """bench/run_bench.sh as `make bench` runs it, with a stub wflab and a stub plots.py: the figures
    go under bench/out/, nothing under docs/; the note is for exit 3 (an unexpected failure) only."""
    shutil.copy(repo("bench", "run_bench.sh"), tmp_path / "run_bench.sh")
    os.makedirs(tmp_path / "bench")
    shutil.move(tmp_path / "run_bench.sh", tmp_path / "bench" / "run_bench.sh")
    _stub(str(tmp_path / "build" / "bin" / "wflab"),
          "#!/bin/bash\nwhile [ $# -gt 0 ]; do [ \"$1\" = --out ] && out=$2; shift; done\n"
          f"mkdir -p \"$out\" && echo '| run |' > \"$out/results.md\"\nexit {bench_rc}\n")
    _stub(str(tmp_path / "python" / "wflab" / "plots.py"),
          "import os, sys\nout = sys.argv[sys.argv.index('--out') + 1]\nos.makedirs(out, exist_ok=True)\n"
          "open(os.path.join(out, 'fig2_power.png'), 'w').write('png')\nprint('plots:', ' '.join(sys.argv[1:]))\n")
    p = subprocess.run(["bash", "bench/run_bench.sh", "build"], cwd=tmp_path, capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    assert not (tmp_path / "docs").exists(), p.stdout
    assert (tmp_path / "bench" / "out" / "paper" / "figures" / "fig2_power.png").is_file(), p.stdout
    assert ("NOTE" in p.stdout) == (bench_rc == 3), p.stdout


def test_make_docs_refreshes_the_committed_figures_from_the_bench(tmp_path):
    figs = tmp_path / "docs" / "figures"
    os.makedirs(figs)
    for name in ("fig2_power.png", "fig7_ampc_study.png"):
        (figs / name).write_text("committed")
    os.makedirs(tmp_path / "bench" / "out" / "paper" / "figures")
    (tmp_path / "bench" / "out" / "paper" / "figures" / "fig2_power.png").write_text("new")
    p = subprocess.run(["bash", repo("scripts", "copy_doc_figures.sh"), str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    assert (figs / "fig2_power.png").read_text() == "new"
    assert (figs / "fig7_ampc_study.png").read_text() == "committed"  # no AMPC study run: kept, and named
    assert "fig7_ampc_study.png kept as committed" in p.stdout, p.stdout
    assert sorted(os.listdir(figs)) == ["fig2_power.png", "fig7_ampc_study.png"]  # no temporary left


def test_importing_the_plot_modules_leaves_sys_path_and_the_backend_alone():
    # Issue 26 item 5: `import wflab.plots` put its folder first on sys.path and forced Agg
    # (which breaks an interactive backend in Jupyter). In a fresh interpreter with another backend:
    code = ("import sys, matplotlib; matplotlib.use('svg'); before = list(sys.path); "
            "import wflab.plots, wflab.sweep_plots; "
            "assert sys.path == before, [p for p in sys.path if p not in before]; "
            "assert matplotlib.get_backend() == 'svg', matplotlib.get_backend(); print('ok')")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ))
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stdout + r.stderr

"""Figures as functions, and the figure files of `shearzone plot` and `study --collect`."""
import os
import re
import shutil
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

import shearzone as sz  # noqa: E402
from conftest import REPO, cli  # noqa: E402

RUN_FILES = sorted(n + e for n in sz.plot.RUN_FIGURES for e in (".png", ".pdf"))


def test_run_figure_functions_draw_into_given_axes(tiny_run):
    run = sz.Run(tiny_run)
    fig, ax = plt.subplots()
    assert sz.plot.omega_map(run, ax=ax) is ax
    assert len(ax.collections) == 1  # the map
    fig, axes = plt.subplots(1, 2)
    assert sz.plot.band_profiles(run, axes=axes) == tuple(axes)
    assert sz.plot.segregation(run, axes=axes) == tuple(axes)
    a = sz.plot.timeseries(run)  # new figure of 2 x 2 axes
    assert a.shape == (2, 2)
    plt.close("all")


def test_shearzone_plot_writes_the_run_figures(tiny_run, tmp_path):
    d = tmp_path / "run"
    shutil.copytree(tiny_run, d, ignore=shutil.ignore_patterns("samples", "checkpoints"))
    out = cli("plot", str(d))  # scripts/plot_run.py through the package
    assert sorted(os.listdir(d / "figures")) == RUN_FILES
    assert out.count("plot_run: wrote figures/") == len(sz.plot.RUN_FIGURES)


@pytest.fixture
def saved(monkeypatch):
    """The names run_figures / study_figures save, without rendering files
    (rendering 300-dpi PNGs and PDFs is most of their time)."""
    names = []

    def save(fig, outdir, name, tag="shearzone"):
        assert fig.axes, name
        names.append(name)
        plt.close(fig)

    monkeypatch.setattr(sz.plot, "save", save)
    return names


def test_a_missing_input_skips_only_its_figures(tiny_run, tmp_path, saved):
    d = tmp_path / "run"
    shutil.copytree(tiny_run, d, ignore=shutil.ignore_patterns("samples", "checkpoints", "segregation.csv"))
    with pytest.warns(sz.plot.ShearzoneWarning, match="segregation.csv not found: skipping segregation"):
        done = sz.plot.run_figures(sz.Run(d), outdir=str(tmp_path / "figs"))
    assert done == saved
    assert sorted(done) == sorted(n for n in sz.plot.RUN_FIGURES if n != "segregation")


def test_an_unreadable_results_json_costs_only_what_needs_it(tiny_run, tmp_path, saved):
    d = tmp_path / "run"
    shutil.copytree(tiny_run, d, ignore=shutil.ignore_patterns("samples", "checkpoints"))
    (d / "results.json").write_text("{ truncated")
    with pytest.warns(sz.plot.ShearzoneWarning) as w:
        done = sz.plot.run_figures(sz.Run(d), outdir=str(tmp_path / "figs"))
    text = "\n".join(str(m.message) for m in w)
    assert "cannot read results.json" in text
    assert "omega_o = " in text  # taken from the rotating core instead of cell.omega
    # band_profiles needs H and R_s from results.json; the others draw without them.
    assert sorted(done) == sorted(n for n in sz.plot.RUN_FIGURES if n != "band_profiles")


def test_study_figures(tiny_study, tmp_path, saved):
    # (`shearzone study --collect` drawing these through scripts/plot_study.py
    # is tested in tests/study/test_study.cpp.)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # every input is there: no fallback, no skipped figure
        done = sz.plot.study_figures(sz.Study(tiny_study), outdir=str(tmp_path / "figs"))
    assert sorted(done) == sorted(saved) == sorted(sz.plot.STUDY_FIGURES)


def test_the_fig6_example_of_docs_python_md_runs(tiny_study, tmp_path, monkeypatch):
    """docs/python.md's worked example, on the tiny study."""
    text = open(os.path.join(REPO, "docs", "python.md")).read()
    m = re.search(r"<!-- fig6 -->\s*```python\n(.*?)```", text, re.S)
    assert m, "docs/python.md lost its Fig. 6 example (marked <!-- fig6 -->)"
    code = m.group(1)
    assert len(code.strip().splitlines()) <= 12
    monkeypatch.chdir(tmp_path)
    exec(compile(code.replace("studies/study-laptop", tiny_study), "docs/python.md", "exec"), {})
    assert os.path.getsize(tmp_path / "fig6.png") > 10000
    plt.close("all")

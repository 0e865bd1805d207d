"""Fixtures: a tiny run and a tiny study made by the CLI once per session
(tests/cli/tiny.toml: a soft-only 90-degree wedge, seconds to run)."""
import os
import subprocess

import pytest

import shearzone as sz

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TINY = os.path.join(REPO, "tests", "cli", "tiny.toml")


def cli(*args):
    """Runs the shearzone binary; returns its stdout (fails the test on a non-zero exit)."""
    exe = sz.binary()
    assert os.path.exists(exe), "%s not built: run 'make build' (or set SHEARZONE_BUILD)" % exe
    p = subprocess.run([exe, *args], capture_output=True, text=True)
    assert p.returncode == 0, "shearzone %s: exit %d\n%s%s" % (" ".join(args), p.returncode, p.stdout, p.stderr)
    return p.stdout


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory):
    """The path of `shearzone run tests/cli/tiny.toml --threads 1`."""
    out = str(tmp_path_factory.mktemp("cli") / "tiny")
    cli("run", TINY, "--out", out, "--quiet", "--threads", "1")
    return out


# Three cases at X = 0, 0.5, 1; species B made as soft as A (and A's friction)
# so that its time step stays tiny.toml's.
TINY_STUDY = """base = "%s"
X = [0, 0.5, 1]
set = ["run.lambda_end=0.3", "analysis.lambda_window=[0.1, 0.3]",
       "species.B.youngs_modulus=50 kPa", "species.B.friction=0.005"]
"""


@pytest.fixture(scope="session")
def tiny_study(tmp_path_factory):
    """The path of a collected three-case study of tiny.toml (no figures drawn)."""
    d = tmp_path_factory.mktemp("study")
    (d / "tiny_study.toml").write_text(TINY_STUDY % TINY)
    out = str(d / "study")
    cli("study", str(d / "tiny_study.toml"), "--out", out, "--jobs", "1", "--threads", "1", "--quiet", "--no-plot")
    return out

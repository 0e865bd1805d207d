"""docs/python.md's editable install works offline, as on a fresh Debian machine."""
import os
import subprocess
import sys

from conftest import REPO


def test_editable_install_in_a_venv_finds_the_package_and_the_built_module(tmp_path):
    venv = tmp_path / "venv"
    # Without pip of its own (seeding it is most of the time): Debian's pip installs into it.
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(venv)], check=True)
    pip = subprocess.run([sys.executable, "-m", "pip", "--python", str(venv / "bin" / "python"), "install", "-q",
                          "--no-build-isolation", "--no-deps", "-e", os.path.join(REPO, "python")],
                         capture_output=True, text=True)
    assert pip.returncode == 0, pip.stdout + pip.stderr
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    p = subprocess.run([str(venv / "bin" / "python"), "-c",
                        "import shearzone as sz; print(sz.__file__); print(sz.core().source_version())"],
                       capture_output=True, text=True, cwd=str(tmp_path), env=env)
    assert p.returncode == 0, p.stderr
    path, version = p.stdout.split()
    assert path == os.path.join(REPO, "python", "shearzone", "__init__.py")
    assert version  # the built module loaded
    assert not [f for f in os.listdir(os.path.join(REPO, "python")) if f.endswith(".egg-info")]

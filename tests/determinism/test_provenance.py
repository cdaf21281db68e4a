"""The lock (``constraints.txt``) pins every package the README's lines install, and every
run records its commit, machine and packages against it (``haisor_bench.provenance``)."""

import json

from haisor_bench.provenance import (installed_packages, lock_status, locked_packages, normalize,
                                     provenance_lines)
from tests.conftest import REPO, cli


def test_every_locked_package_is_installed_at_its_version():
    """Packages the lock does not know (an extra such as Ray) may be installed beside."""
    status = lock_status()
    assert status is not None and status["file"] == "constraints.txt"
    off = {name: v for name, v in status["differ"].items() if v["locked"] is not None}
    assert off == {}, "installed at another version than the lock's: " + ", ".join(
        f"{name} {v['installed']} (locked {v['locked']})" for name, v in off.items())


def test_the_lock_pins_every_declared_dependency():
    import tomllib

    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    declared = project["dependencies"] + project["optional-dependencies"]["test"]
    names = {normalize(spec.split(">")[0].split("=")[0].split("<")[0].split("[")[0].strip()) for spec in declared}
    locked = locked_packages()
    assert names - set(locked) == set()
    assert locked["torch"] == "2.13.0" and "haisor-bench" not in locked


def test_the_readme_lines_install_from_the_lock():
    first, second = [line for line in (REPO / "README.md").read_text().splitlines()
                     if line.startswith("python3.11 -m venv")][:2]
    assert "pip install -c constraints.txt -e . &&" in first
    assert "pip install -c constraints.txt -e '.[test]' &&" in second


def test_a_package_off_the_lock_is_named_in_the_report_header(tmp_path):
    lock = tmp_path / "constraints.txt"
    installed = installed_packages()
    lock.write_text("\n".join(f"{n}=={v}" for n, v in installed.items() if n not in ("numpy", "pip")) + "\nnumpy==0.1\n")
    status = lock_status(lock)
    assert status["differ"] == {"numpy": {"locked": "0.1", "installed": installed["numpy"]}}
    lines = provenance_lines({"commit": {"commit": "0123456789abcdef", "modified": True},
                              "machine": {"processor": "Some CPU", "cores": 2}, "lock": status})
    assert lines[0] == "Code: commit 0123456789ab with local changes."
    assert lines[1] == "Machine: Some CPU, 2 cores."
    assert lines[2].endswith(f", except numpy {installed['numpy']} (locked 0.1).")


def test_a_run_records_and_reports_where_it_ran(tmp_path):
    out = tmp_path / "run"
    result = cli("run", "--agent", "random", "--gen", "designer", "--room", "bedroom", "--scenes", "1",
                 "--manip", "kinematic", "--no-images", "--out", out)
    assert result.returncode == 0, result.stderr
    config = json.loads((out / "config.json").read_text())
    assert config["packages"]["numpy"] == installed_packages()["numpy"]
    assert all(v["locked"] is None for v in config["lock"]["differ"].values())
    assert len(config["lock"]["sha256"]) == 64
    assert config["machine"]["cores"] >= 1
    report = (out / "report.md").read_text()
    assert "Packages: as locked by constraints.txt (sha256 " in report and "Machine: " in report
    assert f"Code: commit {config['commit']['commit'][:12]}" in report

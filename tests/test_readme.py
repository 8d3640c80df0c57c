import re

from .conftest import ROOT


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    blocks = re.findall(r"```(?:bash|sh)?\n(.*?)```", readme, re.S)
    test_cmd = next(b.strip() for b in blocks if "pytest" in b)
    assert test_cmd in ci
    run_cmd = next(b.strip() for b in blocks if "crosswind run configs/quick_robust.yaml" in b)
    assert "pip install" in run_cmd and "constraints.txt" in run_cmd

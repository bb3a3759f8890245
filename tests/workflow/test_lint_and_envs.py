"""The workflow-catalog habits: `snakemake --lint` is clean, and every rule runs in a
conda environment (`--software-deployment-method conda`) that names what it imports.

Creating the environments needs conda and the network, which CI lacks; what is checked
here is that every rule has one, that its file and post-deploy script exist, and that the
rule's script imports no third-party package its environment leaves out (each script's
imports are run in a process that refuses, to the project's modules, any package the
environment does not name).
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from workflow_helpers import REPO, vehicle_config

RULES = REPO / "workflow" / "rules"
RULE = re.compile(r"^rule (\w+):\n(.*?)(?=^\S|\Z)", flags=re.DOTALL | re.MULTILINE)
DIRECTIVE = r"^    {}:\n        \"([^\"]+)\""
# conda package -> the module it provides, where the two names differ
MODULE_OF = {"salib": "SALib", "pyyaml": "yaml", "matplotlib-base": "matplotlib"}
# the interpreter's tooling, not imports of the project
TOOLING = {"python", "pip", "setuptools", "wheel"}

GUARD = """
import importlib, sys

ALLOWED = set(sys.argv[1].split(","))


class Refuse:
    '''Refuses a third-party import made by the project's own code when the rule's
    environment does not name it (the packages' own dependencies come with them).'''

    def find_spec(self, name, path=None, target=None):
        top = name.partition(".")[0]
        if top in ALLOWED or top in sys.stdlib_module_names:
            return None
        frame = sys._getframe(1)
        while frame and frame.f_globals.get("__name__", "").startswith("importlib"):
            frame = frame.f_back
        importer = frame.f_globals.get("__name__", "") if frame else ""
        if importer.partition(".")[0] in ("corrugation", "__main__"):
            raise ImportError(f"{importer} imports {name}: not in the environment")
        return None


sys.meta_path.insert(0, Refuse())
for module in sys.argv[2:]:
    importlib.import_module(module)
"""


def rules() -> dict[str, dict[str, str]]:
    """Every rule of workflow/rules/: its conda file and script, as paths from the repo."""
    found = {}
    for smk in sorted(RULES.glob("*.smk")):
        for name, body in RULE.findall(smk.read_text()):
            entry = {}
            for directive in ("conda", "script"):
                match = re.search(DIRECTIVE.format(directive), body, flags=re.MULTILINE)
                entry[directive] = str((RULES / match.group(1)).resolve()) if match else None
            found[name] = entry
    return found


def environment_modules(env_file: str) -> set[str]:
    dependencies = yaml.safe_load(Path(env_file).read_text())["dependencies"]
    # conda packages, and those a `pip:` entry installs from PyPI
    specs = [s for d in dependencies for s in (d["pip"] if isinstance(d, dict) else [d])]
    names = {re.split(r"[ <>=]", spec, maxsplit=1)[0] for spec in specs}
    return {MODULE_OF.get(name, name) for name in names - TOOLING} | {"corrugation"}


def script_imports(script: str) -> list[str]:
    tree = ast.parse(Path(script).read_text())
    modules = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            modules += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            modules.append(node.module)
    return modules


def test_snakemake_lint_is_clean(workdir):
    workdir.write_config(vehicle_config())
    proc = workdir.run("--lint", check=False)
    assert proc.returncode == 0, proc.output[-3000:]
    assert "Lints for" not in proc.output
    assert "your workflow is in a good condition" in proc.output


def test_every_rule_has_a_conda_environment_and_its_installer():
    found = rules()
    assert {"design", "simulate", "gather", "history", "figures", "report"} <= set(found)
    for name, entry in found.items():
        assert entry["conda"], f"rule {name} has no conda: directive"
        env = Path(entry["conda"])
        assert env.is_file(), f"rule {name}: {env} is missing"
        deploy = env.with_suffix(".post-deploy.sh")
        assert deploy.is_file(), f"{deploy} (installs the project into {env.name}) is missing"
        assert "pip install" in deploy.read_text() and "--editable" in deploy.read_text()


def rules_by_environment() -> dict[str, list[str]]:
    by_env: dict[str, list[str]] = {}
    for name, entry in sorted(rules().items()):
        by_env.setdefault(entry["conda"], []).append(name)
    return by_env


@pytest.mark.parametrize("env", sorted(rules_by_environment()), ids=lambda p: Path(p).stem)
def test_environment_names_what_its_rules_scripts_import(env):
    """One process per environment imports what each of its rules' scripts imports."""
    found = rules()
    modules = sorted(
        {
            module
            for rule in rules_by_environment()[env]
            for module in script_imports(found[rule]["script"])
            if module.partition(".")[0] != "snakemake"
        }
    )
    allowed = environment_modules(env)
    proc = subprocess.run(
        [sys.executable, "-c", GUARD, ",".join(sorted(allowed)), *modules],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, f"{Path(env).name}: {proc.stderr.strip().splitlines()[-1]}"

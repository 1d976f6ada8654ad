"""docs/notebooks/quickstart.ipynb runs top to bottom on a small real run.

The run is made here with the real executable (random initial conditions);
the notebook finds it through RINGPATCH_RUN_DIR. The kernel is this test's
own interpreter, through a kernelspec made for the test, so that a user-level
"python3" kernel pointing at another Python cannot be picked up instead.
"""
import re
import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

import ringpatch
from conftest import NOTEBOOK_KERNEL, outputs

NOTEBOOK = Path("docs") / "notebooks" / "quickstart.ipynb"
ORBITS, DT = 0.05, 20.0
PARAMS = f"""\
[scene]
frame = "patch"
[patch]
lx = 60.0
ly = 120.0
[initial]
source = "random"
surface_density = 500.0
radius = 1.0
density = 500.0
thickness = 20.0
seed = 3
[run]
dt = {DT}
orbits = {ORBITS}
[output]
log_every = 10
"""


def notebook_path() -> Path:
    for folder in Path(__file__).resolve().parents:
        if (folder / NOTEBOOK).is_file():
            return folder / NOTEBOOK
    pytest.fail(f"{NOTEBOOK} not found above {__file__}", pytrace=False)


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory, run_ringpatch):
    work = tmp_path_factory.mktemp("demo")
    (work / "params.toml").write_text(PARAMS)
    run_ringpatch(["run", work / "params.toml", "--output", work / "out"], cwd=work)
    return work / "out"


@pytest.fixture
def kernel_environment(notebook_kernel, monkeypatch, demo_run):
    monkeypatch.setenv("RINGPATCH_RUN_DIR", str(demo_run))


def test_demo_run_ends_at_the_requested_time(demo_run):
    indices = [index for index, _ in ringpatch.snapshot_paths(demo_run)]
    assert indices[0] == 0 and len(indices) >= 2, indices  # initial and final states
    last = ringpatch.last_snapshot(demo_run)
    assert ORBITS <= last.orbits < ORBITS + DT * last.omega / (2 * 3.141592653589793) + 1e-12


def test_quickstart_notebook_runs_and_shows_the_last_snapshot(kernel_environment, demo_run):
    path = notebook_path()
    notebook = nbformat.read(path, as_version=4)
    # Prove which interpreter ran the notebook without editing the notebook file.
    notebook.cells.insert(0, nbformat.v4.new_code_cell("import sys; print(sys.executable)"))
    NotebookClient(notebook, kernel_name=NOTEBOOK_KERNEL, timeout=300,
                   resources={"metadata": {"path": str(path.parent)}}).execute()

    assert outputs(notebook.cells[0], "stream")[0]["text"].strip() == sys.executable
    text = "".join(o["text"] for cell in notebook.cells for o in outputs(cell, "stream"))
    last = ringpatch.last_snapshot(demo_run)
    assert f"{last.path.name}: N = {last.n}," in text
    shown = re.search(r"t = ([0-9.]+) orbits", text)
    assert shown and float(shown.group(1)) == pytest.approx(last.orbits, abs=1e-4)
    images = [o for cell in notebook.cells for o in outputs(cell, "display_data")
              if "image/png" in o.get("data", {})]
    assert len(images) == 2  # the face-on view and the dispersion plot

"""docs/notebooks/suite_analysis.ipynb runs top to bottom on a tiny suite (A-Str-mono, a few steps
per run, made by scripts/sweep/run_suite.sh): it collects the nine runs, draws the suite figure,
the time series, the distributions, the wakes and the face-on view, and what it prints is what
the tables hold."""
import csv
import re
import sys

import nbformat
from nbclient import NotebookClient

from conftest import NOTEBOOK_KERNEL, outputs, repository_root

NOTEBOOK = repository_root() / "docs" / "notebooks" / "suite_analysis.ipynb"


def test_suite_notebook_runs_on_a_tiny_suite(notebook_kernel, monkeypatch, tiny_suite, tmp_path,
                                             ringpatch_exe):
    figures = tmp_path / "figures"
    monkeypatch.setenv("RINGPATCH_SUITE", "A-Str-mono")
    monkeypatch.setenv("RINGPATCH_SUITE_RUNS", str(tiny_suite))
    monkeypatch.setenv("RINGPATCH_FIGURES", str(figures))
    monkeypatch.setenv("RINGPATCH_EXE", str(ringpatch_exe))
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    notebook.cells.insert(0, nbformat.v4.new_code_cell("import sys; print(sys.executable)"))
    NotebookClient(notebook, kernel_name=NOTEBOOK_KERNEL, timeout=600,
                   resources={"metadata": {"path": str(NOTEBOOK.parent)}}).execute()
    assert outputs(notebook.cells[0], "stream")[0]["text"].strip() == sys.executable
    text = "".join(o["text"] for cell in notebook.cells for o in outputs(cell, "stream"))
    assert "9 runs of A-Str-mono" in text and "swept: strength_pa" in text
    # The printed free percentages are the collected table's.
    table = list(csv.DictReader(open(figures / "A-Str-mono.csv")))
    printed = dict(re.findall(r"(A-Str-mono-\d+) strength_pa = .*?: free\s+([0-9.]+)", text))
    assert len(printed) == 9
    for row in table:
        assert float(printed[row["index"]]) == round(float(row["free_percent"]), 1)
    images = [o for cell in notebook.cells for o in outputs(cell, "display_data")
              if "image/png" in o.get("data", {})]
    assert len(images) == 5  # suite, time series, distributions, wakes, face-on
    for name in ("A-Str-mono_suite", "A-Str-mono-1_time_series", "A-Str-mono-1_distributions",
                 "A-Str-mono-1_wakes", "A-Str-mono-1_face_on"):
        assert (figures / f"{name}.png").stat().st_size > 5000, name
    assert re.search(r"wake wavelength [0-9.]+ m = [0-9.]+ lambda_crit, pitch -?[0-9.]+ deg", text)

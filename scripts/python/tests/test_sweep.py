"""run_suite.sh -> collect.py -> plot_suite on a tiny suite (a few steps each): one table row per
run with the suite's parameters and the averaged analysis columns, and the figure."""
import csv
import os
import subprocess
import sys

from conftest import repository_root

ROOT = repository_root()


def test_suite_collected_and_plotted(ringpatch_exe, tiny_suite, tmp_path):
    env = dict(os.environ, RINGPATCH_EXE=str(ringpatch_exe))
    runs = tiny_suite
    table, png = tmp_path / "str.csv", tmp_path / "str.png"
    done = subprocess.run([sys.executable, str(ROOT / "scripts/sweep/collect.py"), "A-Str-mono",
                           "--runs", str(runs), "--out", str(table), "--plot", str(png),
                           "--rays", "2000"], check=True, env=env, capture_output=True, text=True)
    assert "9 runs of A-Str-mono" in done.stdout
    rows = list(csv.DictReader(open(table)))
    assert [r["index"] for r in rows][:2] == ["A-Str-mono-1", "A-Str-mono-2"]
    assert float(rows[0]["strength_pa"]) == 1e-5 and rows[-1]["strength_pa"] == "inf"
    assert all(float(r["n_particles"]) == 4663 for r in rows)  # a quarter of each side
    assert {"free_percent", "free_percent_sigma", "alpha", "alpha_sigma", "r_max", "tau_phys",
            "scale_height", "wake_wavelength"} <= rows[0].keys()
    assert png.stat().st_size > 10000
    # A-Str-mono-8 is A-M1-mono-7 (same_as): collected through the link, run once.
    assert (runs / "A-Str-mono-8").is_symlink()

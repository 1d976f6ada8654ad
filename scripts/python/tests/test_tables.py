"""ringpatch.tables and the --csv / --earlier options: a run continued from a checkpoint in a new
directory (its earlier snapshots gone) gives the whole run's rows when handed the earlier table."""
import math
import shutil
import subprocess
import sys

import numpy as np
import pytest

from ringpatch.tables import read_rows, with_earlier, write_rows


def ringpatch_py(*args):
    return subprocess.run([sys.executable, "-m", "ringpatch", *map(str, args)],
                          capture_output=True, text=True, timeout=120)


def test_rows_survive_the_table_bit_for_bit(tmp_path):
    rows = [{"time": 0.1 + k / 3, "orbits": k / 7, "members": k, "nothing": math.nan}
            for k in range(5)]
    back = read_rows(write_rows(rows, tmp_path / "t.csv"))
    assert [r["members"] for r in back] == list(range(5))
    assert all(isinstance(r["members"], int) for r in back)
    for r, b in zip(rows, back):
        assert b["time"] == r["time"] and b["orbits"] == r["orbits"] and math.isnan(b["nothing"])
    assert not list(tmp_path.glob(".*tmp"))  # no temporary left behind


def test_a_malformed_table_names_its_line(tmp_path):
    (tmp_path / "t.csv").write_text("time,orbits,n\n1.0,0.1,3\n2.0,x,4\n")
    with pytest.raises(ValueError, match=r"t.csv: line 3: orbits = 'x' is not a number"):
        read_rows(tmp_path / "t.csv")
    (tmp_path / "t.csv").write_text("time,orbits,n\n1.0,0.1\n")
    with pytest.raises(ValueError, match="line 2: expected 3 values, found 2"):
        read_rows(tmp_path / "t.csv")
    (tmp_path / "t.csv").write_text("when,n\n")
    with pytest.raises(ValueError, match="line 1: expected a header with 'time' and 'orbits'"):
        read_rows(tmp_path / "t.csv")


def test_earlier_rows_go_in_front_and_the_snapshots_at_hand_win():
    earlier = [{"time": t, "orbits": t, "v": -1} for t in (2.0, 0.0, 1.0, 3.0)]
    rows = [{"time": t, "orbits": t, "v": 1} for t in (2.0, 3.0, 4.0)]
    joined = with_earlier(rows, earlier)
    assert [r["time"] for r in joined] == [0.0, 1.0, 2.0, 3.0, 4.0]
    assert [r["v"] for r in joined] == [-1, -1, 1, 1, 1]


def _run_dir(path, make_snapshot, times):
    path.mkdir()
    rng = np.random.default_rng(3)
    for k, t in enumerate(times):
        ids = rng.integers(-1, 4, 40)
        make_snapshot(path / f"snapshot_{k:05d}.h5", n=40, time=t, aggregate_ids=ids, seed=k)


def test_population_of_a_continued_run_with_the_earlier_table_is_the_whole_run(tmp_path,
                                                                              make_snapshot):
    _run_dir(tmp_path / "whole", make_snapshot, [0.0, 100.0, 200.0, 300.0, 400.0])
    done = ringpatch_py("population", tmp_path / "whole", "--csv", tmp_path / "whole.csv")
    assert done.returncode == 0, done.stderr
    # The continuation's directory: the last two snapshots only (renumbered, as a new run
    # directory would hold them), the table of the first three.
    (tmp_path / "later").mkdir()
    for k in (3, 4):
        shutil.copy(tmp_path / "whole" / f"snapshot_{k:05d}.h5",
                    tmp_path / "later" / f"snapshot_{k - 3:05d}.h5")
    first = read_rows(tmp_path / "whole.csv")[:3]
    write_rows(first, tmp_path / "first.csv")
    png = tmp_path / "pop.png"
    joined = ringpatch_py("population", tmp_path / "later", "--earlier", tmp_path / "first.csv",
                          "--png", png, "--csv", tmp_path / "joined.csv")
    assert joined.returncode == 0, joined.stderr
    assert joined.stdout == done.stdout
    assert read_rows(tmp_path / "joined.csv") == read_rows(tmp_path / "whole.csv")
    assert png.stat().st_size > 1000


def test_stirring_with_the_earlier_table_and_a_bad_table(tmp_path, make_snapshot):
    for k, t in enumerate([0.0, 50.0, 100.0]):
        make_snapshot(tmp_path / f"snapshot_{k:05d}.h5", n=30, time=t, seed=k)
    paths = [tmp_path / f"snapshot_{k:05d}.h5" for k in range(3)]
    whole = ringpatch_py("stirring", *paths, "--csv", tmp_path / "whole.csv")
    assert whole.returncode == 0, whole.stderr
    write_rows(read_rows(tmp_path / "whole.csv")[:2], tmp_path / "first.csv")
    joined = ringpatch_py("stirring", paths[2], "--earlier", tmp_path / "first.csv")
    assert joined.returncode == 0, joined.stderr
    assert joined.stdout == whole.stdout
    (tmp_path / "bad.csv").write_text("time,orbits\n1.0\n")
    bad = ringpatch_py("stirring", paths[2], "--earlier", tmp_path / "bad.csv")
    assert bad.returncode == 66 and "bad.csv: line 2: expected 2 values, found 1" in bad.stderr

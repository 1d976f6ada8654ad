"""`python -m ringpatch`: the command line shell scripts call, run as a separate process."""
import subprocess
import sys

import pytest


def ringpatch_py(*args):
    return subprocess.run([sys.executable, "-m", "ringpatch", *map(str, args)],
                          capture_output=True, text=True, timeout=120)


def test_face_on_writes_the_png(snapshot_file):
    path, _ = snapshot_file
    png = path.parent / "out.png"
    done = ringpatch_py("face-on", path, png, "--dpi", "40")
    assert done.returncode == 0, done.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_summary_prints_index_orbits_and_count_per_snapshot(tmp_path, make_snapshot):
    omega = 1e-4
    period = 2 * 3.141592653589793 / omega
    for index, (orbits, n) in {0: (0.0, 5), 7: (0.25, 9), 12: (1.5, 4)}.items():
        make_snapshot(tmp_path / f"snapshot_{index:05d}.h5", time=orbits * period, omega=omega, n=n)
    make_snapshot(tmp_path / "checkpoint_00012.h5", n=3)
    done = ringpatch_py("summary", tmp_path)
    assert done.returncode == 0, done.stderr
    rows = [line.split() for line in done.stdout.splitlines()]
    assert [(int(i), float(t), int(n)) for i, t, n in rows] == [(0, 0.0, 5), (7, 0.25, 9), (12, 1.5, 4)]


@pytest.mark.parametrize("command", ["face-on", "summary"])
def test_missing_input_exits_66_and_names_it(tmp_path, command):
    missing = tmp_path / "nothing_here"
    args = [missing, tmp_path / "out.png"] if command == "face-on" else [missing]
    done = ringpatch_py(command, *args)
    assert done.returncode == 66
    assert "nothing_here" in done.stderr


def test_run_directory_without_snapshots_exits_66(tmp_path):
    done = ringpatch_py("summary", tmp_path)
    assert done.returncode == 66
    assert "no snapshot_NNNNN.h5 files" in done.stderr


def test_unwritable_output_exits_74(snapshot_file):
    path, _ = snapshot_file
    done = ringpatch_py("face-on", path, path.parent / "no-such-dir" / "out.png")
    assert done.returncode == 74
    assert "cannot write" in done.stderr and "no-such-dir" in done.stderr


def test_bad_usage_exits_64():
    assert ringpatch_py("face-on").returncode == 64
    assert ringpatch_py("no-such-command").returncode == 64

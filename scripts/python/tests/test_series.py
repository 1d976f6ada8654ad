"""ringpatch.series / snapshot_paths / last_snapshot: which files of a run directory, in which order."""
import pytest

import ringpatch

STEPS = {0: 0, 2: 200, 10: 1000, 100000: 10_000_000}  # index -> step written in the file


@pytest.fixture
def run_dir(tmp_path, make_snapshot):
    for index, step in STEPS.items():
        make_snapshot(tmp_path / f"snapshot_{index:05d}.h5", step=step, time=10.0 * step)
    # Not snapshots: a checkpoint, the sidecar, a file being written, another program's file.
    make_snapshot(tmp_path / "checkpoint_00003.h5", step=300)
    make_snapshot(tmp_path / "snapshot_00004.h5.tmp", step=400)
    (tmp_path / "snapshots.xmf").write_text("<Xdmf/>")
    (tmp_path / "snapshot_final.h5").write_text("")
    return tmp_path


def test_snapshot_paths_are_in_numeric_index_order(run_dir):
    found = ringpatch.snapshot_paths(run_dir)
    assert [index for index, _ in found] == [0, 2, 10, 100000]
    assert [path.name for _, path in found] == [f"snapshot_{i:05d}.h5" for i in (0, 2, 10, 100000)]


def test_series_yields_snapshots_in_order_and_skips_checkpoints(run_dir):
    assert [snap.step for snap in ringpatch.series(run_dir)] == list(STEPS.values())


def test_series_reads_lazily(run_dir):
    # A damaged later snapshot must not stop reading the earlier ones.
    (run_dir / "snapshot_00010.h5").write_text("truncated")
    snapshots = ringpatch.series(run_dir)
    assert next(snapshots).step == 0
    assert next(snapshots).step == 200
    with pytest.raises(ValueError, match="snapshot_00010.h5"):
        next(snapshots)


def test_last_snapshot_is_the_highest_index(run_dir):
    assert ringpatch.last_snapshot(run_dir).step == STEPS[100000]


def test_missing_directory_fails_at_the_call(tmp_path):
    with pytest.raises(FileNotFoundError, match="no-such-run"):
        ringpatch.series(tmp_path / "no-such-run")


def test_directory_without_snapshots(tmp_path):
    assert list(ringpatch.series(tmp_path)) == []
    with pytest.raises(FileNotFoundError, match="no snapshot_NNNNN.h5 files"):
        ringpatch.last_snapshot(tmp_path)

"""ringpatch.load / read_header on synthetic snapshot files: exact contents and errors."""
import math

import h5py
import numpy as np
import pytest

import ringpatch
from ringpatch.snapshot import OPTIONAL_PARTICLE_DATASETS, PARTICLE_DATASETS

FIELDS = {name: field for name, (field, _) in {**PARTICLE_DATASETS, **OPTIONAL_PARTICLE_DATASETS}.items()}


def assert_same_array(actual, expected):
    assert actual.dtype == expected.dtype
    assert actual.shape == expected.shape
    # Bitwise: the reader must not convert or reorder anything.
    assert actual.tobytes() == expected.tobytes()


@pytest.mark.parametrize("accelerations", [False, True])
def test_load_returns_exactly_the_particle_arrays_written(tmp_path, make_snapshot, accelerations):
    path = tmp_path / "snapshot_00004.h5"
    written = make_snapshot(path, n=17, accelerations=accelerations,
                            aggregate_ids=[-1] * 10 + [3] * 4 + [8] * 3)
    snap = ringpatch.load(path)
    assert snap.n == 17
    for name, data in written["particles"].items():
        assert_same_array(getattr(snap, FIELDS[name]), data)
    if not accelerations:
        assert snap.accelerations is None
    assert snap.aggregates.keys() == written["aggregates"].keys()
    for name, data in written["aggregates"].items():
        assert_same_array(snap.aggregates[name], data)
    np.testing.assert_array_equal(snap.is_free, np.arange(17) < 10)


def test_header_parameters_and_units_become_plain_values(tmp_path, make_snapshot):
    path = tmp_path / "snapshot_00002.h5"
    written = make_snapshot(path, time=9000.0, step=900, omega=2e-4, patch=(60.0, 120.0, 0.0))
    snap = ringpatch.load(path)
    assert snap.time == 9000.0 and isinstance(snap.time, float)
    assert snap.step == 900 and isinstance(snap.step, int)
    assert snap.omega == 2e-4
    assert snap.orbits == pytest.approx(9000.0 * 2e-4 / (2 * math.pi), rel=1e-15)
    np.testing.assert_array_equal(snap.patch_size, [60.0, 120.0, 0.0])
    assert snap.header["Code"] == "ringpatch"  # fixed-length bytes decoded
    assert snap.header["Dimension"] == 3 and type(snap.header["Dimension"]) is int
    np.testing.assert_array_equal(snap.header["NumPart_Total"], written["header"]["NumPart_Total"])
    assert snap.parameters == written["parameters"]
    assert type(snap.parameters["gravity.enabled"]) is bool
    assert snap.units["UnitLength_in_cm"] == 100.0
    assert snap.code["ranks"] == 1
    assert ringpatch.read_header(path).keys() == snap.header.keys()


def test_orbits_is_nan_without_orbital_frequency(tmp_path, make_snapshot):
    path = tmp_path / "box.h5"
    make_snapshot(path, time=5.0, omega=0.0)
    assert math.isnan(ringpatch.load(path).orbits)


def test_by_id_orders_every_particle_array_by_particle_id(tmp_path, make_snapshot):
    path = tmp_path / "s.h5"
    written = make_snapshot(path, n=30, accelerations=True)["particles"]
    snap = ringpatch.load(path).by_id()
    order = np.argsort(written["ParticleIDs"])
    np.testing.assert_array_equal(snap.ids, np.arange(30, dtype=np.uint64))
    for name, data in written.items():
        np.testing.assert_array_equal(getattr(snap, FIELDS[name]), data[order])


def test_empty_aggregates_table_gives_zero_rows(snapshot_file):
    path, _ = snapshot_file
    aggregates = ringpatch.load(path).aggregates
    assert aggregates["AggregateIDs"].shape == (0,)
    assert aggregates["Orientation"].shape == (0, 9)


def test_missing_file_raises_file_not_found_naming_it(tmp_path):
    path = tmp_path / "snapshot_00099.h5"
    with pytest.raises(FileNotFoundError, match="snapshot_00099.h5"):
        ringpatch.load(path)


def test_file_that_is_not_hdf5_is_a_value_error(tmp_path):
    path = tmp_path / "snapshot_00000.h5"
    path.write_text("not hdf5")
    with pytest.raises(ValueError, match=r"snapshot_00000\.h5: not an HDF5 file"):
        ringpatch.load(path)


@pytest.mark.parametrize("dataset", ["Coordinates", "Radii", "AggregateIDs", "CanonicalMomentumY"])
def test_missing_dataset_is_named_with_the_file(snapshot_file, dataset):
    path, _ = snapshot_file
    with h5py.File(path, "r+") as f:
        del f["PartType1"][dataset]
    with pytest.raises(ValueError, match=rf"snapshot_00000\.h5: /PartType1/{dataset}: missing dataset"):
        ringpatch.load(path)


@pytest.mark.parametrize("group", ["Header", "PartType1"])
def test_missing_group_is_named(snapshot_file, group):
    path, _ = snapshot_file
    with h5py.File(path, "r+") as f:
        del f[group]
    with pytest.raises(ValueError, match=rf"snapshot_00000\.h5: missing group /{group}"):
        ringpatch.load(path)


def test_missing_header_attribute_is_named(snapshot_file):
    path, _ = snapshot_file
    with h5py.File(path, "r+") as f:
        del f["Header"].attrs["OrbitalFrequency"]
    with pytest.raises(ValueError, match="/Header lacks attribute.*OrbitalFrequency"):
        ringpatch.read_header(path)


def test_dataset_of_wrong_length_is_rejected(snapshot_file):
    path, written = snapshot_file
    with h5py.File(path, "r+") as f:
        del f["PartType1/Masses"]
        f["PartType1"].create_dataset("Masses", data=written["particles"]["Masses"][:-1])
    with pytest.raises(ValueError, match=r"/PartType1/Masses: 11 rows, but Coordinates has 12"):
        ringpatch.load(path)


def test_dataset_of_wrong_shape_is_rejected(snapshot_file):
    path, written = snapshot_file
    with h5py.File(path, "r+") as f:
        del f["PartType1/Spins"]
        f["PartType1"].create_dataset("Spins", data=written["particles"]["Spins"][:, :2])
    with pytest.raises(ValueError, match=r"/PartType1/Spins: shape \(12, 2\), expected \(N, 3\)"):
        ringpatch.load(path)


def test_particle_count_must_match_header(snapshot_file):
    path, _ = snapshot_file
    with h5py.File(path, "r+") as f:
        f["Header"].attrs["NumPart_ThisFile"] = np.array([0, 13, 0, 0, 0, 0], dtype=np.uint64)
    with pytest.raises(ValueError, match="NumPart_ThisFile.*holds 12 particles"):
        ringpatch.load(path)

"""yt and pynbody see a snapshot as h5py does: every particle, positions in m, masses in kg.

One snapshot written by the real program (a 40 m x 100 m patch, so about half the particles
have x < 0 and BoxSize = ly is not lx) and hand-made ones whose particles sit on the patch's
edges, in a flat layer, or beyond the patch. The expected values are what h5py reads from the
file (or what the test wrote) and domains worked out here from the patch size; yt drops
particles outside its domain silently, so the counts are a real check.
"""
import h5py
import numpy as np
import pytest

import ringpatch
from ringpatch import viewers

LX, LY = 40.0, 100.0
PARAMS = f"""\
[patch]
lx = {LX}
ly = {LY}
[gravity]
enabled = false
[run]
orbits = 0.002
"""


@pytest.fixture(scope="module")
def real_snapshot(tmp_path_factory, run_ringpatch):
    """The last snapshot of 21 steps of ringpatch's random ring patch, without gravity."""
    work = tmp_path_factory.mktemp("viewers")
    (work / "params.toml").write_text(PARAMS)
    run_ringpatch(["run", work / "params.toml", "--output", work / "out"], cwd=work)
    return ringpatch.last_snapshot(work / "out").path


def on_disk(path):
    with h5py.File(path, "r") as f:
        group = f["PartType1"]
        data = {name: group[name][()] for name in
                ("Coordinates", "Velocities", "Masses", "Radii", "ParticleIDs")}
        data["Time"] = float(f["Header"].attrs["Time"])
        data["PatchSize"] = f["Header"].attrs["PatchSize"][()]
    return data


def hand_made(make_snapshot, path, coordinates, patch, radii=None):
    """A conftest snapshot plus the keys GADGET readers need that src/io/state_file.cpp writes."""
    written = make_snapshot(path, coordinates=np.asarray(coordinates, float), patch=patch,
                            radii=radii, time=1234.5)
    with h5py.File(path, "a") as f:
        f["Header"].attrs["NumFilesPerSnapshot"] = np.int64(1)
    return written


def by_id(ids, *arrays):
    order = np.argsort(np.asarray(ids, dtype=np.float64), kind="stable")
    return [np.asarray(a)[order] for a in arrays]


def assert_yt_matches_file(path, expected_box=None, **kw):
    pytest.importorskip("yt")
    file = on_disk(path)
    n = len(file["Masses"])
    ds = viewers.to_yt(path, **kw)
    ad = ds.all_data()
    pos = ad["PartType1", "particle_position"].to("m")
    left, right = ds.domain_left_edge.to("m").d, ds.domain_right_edge.to("m").d
    if expected_box is not None:
        np.testing.assert_allclose(np.column_stack([left, right]), expected_box, rtol=1e-14)
    assert len(pos) == n and len(ad["all", "particle_mass"]) == n
    assert np.all((pos.d >= left) & (pos.d < right)), "a particle outside yt's domain"
    yt_ids = ad["PartType1", "ParticleIDs"].d
    got_pos, got_vel, got_mass, got_radius = by_id(
        yt_ids, pos.d, ad["PartType1", "particle_velocity"].to("m/s").d,
        ad["PartType1", "particle_mass"].to("kg").d,
        ad["PartType1", "particle_sphere_radius"].to("m").d)
    want_pos, want_vel, want_mass, want_radius = by_id(
        file["ParticleIDs"], file["Coordinates"], file["Velocities"], file["Masses"], file["Radii"])
    np.testing.assert_allclose(got_pos, want_pos, rtol=1e-15, atol=1e-12)
    np.testing.assert_allclose(got_vel, want_vel, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(got_mass, want_mass, rtol=1e-15)
    np.testing.assert_allclose(got_radius, want_radius, rtol=1e-15)
    total = ad.quantities.total_quantity(("PartType1", "particle_mass")).to("kg")
    assert float(total) == pytest.approx(want_mass.sum(), rel=1e-13)
    assert float(ds.current_time.to("s")) == pytest.approx(file["Time"], rel=1e-15)
    assert float(ds.length_unit.to("m")) == pytest.approx(1.0, rel=1e-15)
    return ds


def test_yt_sees_every_particle_of_a_real_snapshot_in_metres_and_kg(real_snapshot):
    file = on_disk(real_snapshot)
    x = file["Coordinates"]
    assert (x[:, 0] < 0).sum() > len(x) / 4, "the check needs particles left of the centre"
    top = np.max(np.abs(x[:, 2]) + file["Radii"])
    box = [[-LX / 2, LX / 2], [-LY / 2, LY / 2], [-1.5 * top, 1.5 * top]]
    assert_yt_matches_file(real_snapshot, expected_box=box)


def test_yt_keeps_particles_on_the_patch_edges_and_in_a_flat_layer(tmp_path, make_snapshot):
    """lx > ly (BoxSize = lx); particles on the lower edges and one ulp below the upper ones.
    Without the upper edges moved 1e-9 widths above those, yt 4.4 writes past its index and
    this process segfaults."""
    lx, ly = 300.0, 50.0
    below = np.nextafter
    coordinates = [[-lx / 2, -ly / 2, 0.0], [below(lx / 2, 0), below(ly / 2, 0), 0.0],
                   [-lx / 2, below(ly / 2, 0), 0.0], [0.0, 0.0, 0.0], [12.5, -3.25, 0.0]]
    radii = [0.5, 0.5, 2.0, 0.5, 0.5]
    path = tmp_path / "edges.h5"
    hand_made(make_snapshot, path, coordinates, (lx, ly, 0.0), radii)
    # A flat layer: the half-height is 1.5 times the largest radius.
    upper = lambda edge, width: below(edge, 0) + 1e-9 * width  # noqa: E731
    assert_yt_matches_file(path, expected_box=[[-150, upper(150, 300)], [-25, upper(25, 50)],
                                               [-3.0, 3.0]])


def test_yt_widens_the_domain_for_particles_beyond_the_patch(tmp_path, make_snapshot):
    """A scene without boundaries keeps PatchSize but its particles may wander out of it."""
    path = tmp_path / "beyond.h5"
    hand_made(make_snapshot, path, [[-30.0, 0.0, 1.0], [20.0, 8.0, -2.0], [0.0, -1.0, 0.0]],
              (40.0, 10.0, 0.0), radii=[1.0, 1.0, 1.0])
    # x: -30 lies below the edge -20, so -30 - R; 20 is on the upper edge, so 20 + R. y: 8 + R.
    assert_yt_matches_file(path, expected_box=[[-31, 21], [-5, 9], [-4.5, 4.5]])


def test_yt_z_half_height_is_the_callers_and_too_small_a_one_is_refused(real_snapshot):
    pytest.importorskip("yt")
    ds = assert_yt_matches_file(real_snapshot, z_half_height=50.0)
    assert float(ds.domain_right_edge[2].to("m")) == 50.0
    with pytest.raises(ValueError, match="z_half_height = 1.0 m, but particles reach"):
        viewers.to_yt(real_snapshot, z_half_height=1.0)


def test_yt_refuses_a_file_without_num_files_per_snapshot(tmp_path, make_snapshot):
    pytest.importorskip("yt")
    path = tmp_path / "old.h5"
    hand_made(make_snapshot, path, [[0.0, 0.0, 0.0]], (10.0, 10.0, 0.0))
    with h5py.File(path, "a") as f:
        del f["Header"].attrs["NumFilesPerSnapshot"]
    with pytest.raises(ValueError, match="lacks NumFilesPerSnapshot"):
        viewers.to_yt(path)


@pytest.mark.filterwarnings("ignore::UserWarning")  # pynbody: "no cosmological factors" etc.
def test_plain_pynbody_load_gives_metres_and_kg(real_snapshot):
    """pynbody reads /Units itself; its units carry factors a and h**-1 (both 1 here) and its
    time is a cosmological age, which to_pynbody replaces."""
    pynbody = pytest.importorskip("pynbody")
    file = on_disk(real_snapshot)
    snap = pynbody.load(str(real_snapshot))
    assert len(snap) == len(file["Masses"])
    np.testing.assert_allclose(snap["pos"].in_units("m"), file["Coordinates"], rtol=1e-15)
    np.testing.assert_allclose(snap["vel"].in_units("m s**-1"), file["Velocities"], rtol=1e-15)
    np.testing.assert_allclose(snap["mass"].in_units("kg"), file["Masses"], rtol=1e-15)


@pytest.mark.parametrize("which", ["real", "hand-made"])
def test_to_pynbody_gives_si_units_and_the_files_values(which, real_snapshot, tmp_path,
                                                        make_snapshot):
    pytest.importorskip("pynbody")
    if which == "real":
        path = real_snapshot
    else:
        path = tmp_path / "hand.h5"
        rng = np.random.default_rng(3)
        hand_made(make_snapshot, path, rng.uniform([-60, -20, -4], [60, 20, 4], (30, 3)),
                  (120.0, 40.0, 0.0))
    file = on_disk(path)
    snap = viewers.to_pynbody(path)
    assert len(snap) == len(snap.dm) == len(file["Masses"])
    assert (str(snap["pos"].units), str(snap["vel"].units), str(snap["mass"].units),
            str(snap["Radii"].units)) == ("m", "m s**-1", "kg", "m")
    np.testing.assert_allclose(snap["pos"], file["Coordinates"], rtol=1e-15, atol=1e-12)
    np.testing.assert_allclose(snap["vel"], file["Velocities"], rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(snap["mass"], file["Masses"], rtol=1e-15)
    np.testing.assert_allclose(snap["Radii"], file["Radii"], rtol=1e-15)
    assert str(snap["Spins"].units) == "s**-1"
    np.testing.assert_array_equal(snap["iord"], file["ParticleIDs"])
    assert float(snap["mass"].sum()) == pytest.approx(file["Masses"].sum(), rel=1e-13)
    assert snap.properties["time"].in_units("s") == pytest.approx(file["Time"], rel=1e-15)
    assert "boxsize" not in snap.properties
    np.testing.assert_array_equal(snap.properties["PatchSize"], file["PatchSize"])

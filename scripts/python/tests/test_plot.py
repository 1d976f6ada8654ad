"""ringpatch.plot: face-on PNGs are valid, written atomically, and show particles to scale."""
import struct

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

import ringpatch
from ringpatch.colours import FREE_COLOUR, aggregate_colours

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


@pytest.mark.parametrize("given", ["path", "snapshot"])
def test_plot_face_on_writes_a_png(snapshot_file, given):
    path, _ = snapshot_file
    source = path if given == "path" else ringpatch.load(path)
    png = path.parent / "face_on.png"
    assert ringpatch.plot_face_on(source, png, dpi=50) == png
    width, height = png_size(png)
    assert (width, height) == (int(50 * (8.0 * 100 / 200 + 2.0)), 50 * 8)  # 100 m x 200 m patch
    assert png.stat().st_size > 5000
    assert sorted(p.name for p in path.parent.iterdir()) == ["face_on.png", path.name]


def test_failed_plot_leaves_the_old_png_and_no_temporary(snapshot_file, monkeypatch):
    path, _ = snapshot_file
    png = path.parent / "face_on.png"
    png.write_bytes(b"old picture")

    def broken_savefig(self, out, **kwargs):
        out.write(b"\x89PNG half")
        raise OSError("disk full")
    monkeypatch.setattr(Figure, "savefig", broken_savefig)
    with pytest.raises(OSError, match="disk full"):
        ringpatch.plot_face_on(path, png)
    assert png.read_bytes() == b"old picture"
    assert sorted(p.name for p in path.parent.iterdir()) == ["face_on.png", path.name]


@pytest.fixture
def rendered(tmp_path, make_snapshot):
    """A free disc, a two-member body (id 4) and a one-pair body (id 5), drawn at a known scale:
    (snapshot, axes, RGBA pixels)."""
    path = tmp_path / "snapshot_00001.h5"
    make_snapshot(path, patch=(100.0, 100.0, 0.0),
                  coordinates=[[-20.0, 0.0, 0.0], [20.0, 30.0, 0.0], [20.0, 40.0, 0.0],
                               [20.0, -30.0, 0.0], [20.0, -40.0, 0.0]],
                  radii=[8.0, 5.0, 5.0, 5.0, 5.0], aggregate_ids=[-1, 4, 4, 5, 5])
    snap = ringpatch.load(path)
    figure = Figure(figsize=(6, 6), dpi=100)
    canvas = FigureCanvasAgg(figure)
    ax = figure.add_subplot()
    ringpatch.draw_face_on(snap, ax)
    canvas.draw()
    return snap, ax, np.asarray(canvas.buffer_rgba(), dtype=float) / 255.0


def row_through(ax, pixels, x, y):
    """The row of pixels through data point (x, y), and the column of that point."""
    column, row = ax.transData.transform((x, y))
    return pixels[int(round(pixels.shape[0] - row)), :, :], int(round(column))


def matching(pixels, colour):
    return np.all(np.abs(pixels - colour) < 2.5 / 255.0, axis=-1)


def centre_colour(ax, pixels, x, y):
    row, centre = row_through(ax, pixels, x, y)
    return row[centre]


@pytest.mark.parametrize("particle", [0, 1])
def test_discs_have_the_particles_true_radius_and_colour(rendered, particle):
    snap, ax, pixels = rendered
    x, y, _ = snap.coordinates[particle]
    r = snap.radii[particle]
    colour = to_rgba("lightgrey") if particle == 0 else to_rgba("tab:purple")  # palette[4 % 9]
    row, centre = row_through(ax, pixels, x, y)
    diameter_pixels = ax.transData.transform((x + r, y))[0] - ax.transData.transform((x - r, y))[0]
    inside = matching(row, colour)
    assert inside[centre]
    # Anti-aliasing blurs about one pixel at each edge.
    assert abs(inside.sum() - diameter_pixels) <= 3


def test_members_share_their_body_colour_and_bodies_differ(rendered):
    snap, ax, pixels = rendered
    seen = [centre_colour(ax, pixels, *snap.coordinates[i, :2]) for i in range(snap.n)]
    np.testing.assert_allclose(seen[1], seen[2], atol=2.5 / 255.0)
    np.testing.assert_allclose(seen[3], seen[4], atol=2.5 / 255.0)
    np.testing.assert_allclose(seen[3], to_rgba("tab:brown"), atol=2.5 / 255.0)  # palette[5]
    assert np.abs(seen[1] - seen[3]).max() > 0.2
    for member in (1, 2, 3, 4):
        row, centre = row_through(ax, pixels, *snap.coordinates[member, :2])
        assert not matching(row[centre - 3:centre + 4], to_rgba(FREE_COLOUR)).any()


def test_bodies_are_drawn_over_free_particles(tmp_path, make_snapshot):
    # A member listed before a free particle it overlaps stays visible at its centre.
    path = tmp_path / "snapshot_00002.h5"
    make_snapshot(path, patch=(100.0, 100.0, 0.0),
                  coordinates=[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], radii=[5.0, 10.0],
                  aggregate_ids=[2, -1])
    figure = Figure(figsize=(4, 4), dpi=100)
    canvas = FigureCanvasAgg(figure)
    ax = figure.add_subplot()
    ringpatch.draw_face_on(ringpatch.load(path), ax)
    canvas.draw()
    pixels = np.asarray(canvas.buffer_rgba(), dtype=float) / 255.0
    np.testing.assert_allclose(centre_colour(ax, pixels, 0.0, 0.0), aggregate_colours([2])[0],
                               atol=2.5 / 255.0)


def test_axes_show_the_patch_with_equal_aspect_and_labels(rendered):
    snap, ax, _ = rendered
    assert ax.get_aspect() == 1.0
    assert ax.get_xlim()[0] <= -50.0 and ax.get_xlim()[1] >= 50.0
    assert ax.get_ylim()[0] <= -50.0 and ax.get_ylim()[1] >= 50.0
    assert "radial" in ax.get_xlabel() and "[m]" in ax.get_xlabel()
    assert "azimuthal" in ax.get_ylabel() and "[m]" in ax.get_ylabel()
    # 1 free particle of 5; two bodies of two members each.
    assert ax.get_title() == "t = 0.000 orbits, N = 5\n20.0% free, 2 aggregates (largest 2 members)"


def test_title_of_a_snapshot_without_aggregates(snapshot_file):
    path, _ = snapshot_file
    snap = ringpatch.load(path)
    assert ringpatch.plot.title(snap) == f"t = 0.000 orbits, N = {snap.n}\n100.0% free, 0 aggregates"

"""ringpatch.colours: free particles light grey, each body in one palette colour by its id."""
import numpy as np
import pytest
from matplotlib.colors import to_rgba

from ringpatch.colours import (AGGREGATE_PALETTE, FREE_COLOUR, PALETTE_SIZE, aggregate_colours,
                               particle_colours)

IDS = np.arange(1000)
LIGHT_GREY = to_rgba("lightgrey")


def test_free_particles_get_the_light_grey_free_colour():
    colours = particle_colours(np.array([-1, 5, -1, -7]))
    np.testing.assert_array_equal(colours[[0, 2, 3]], [LIGHT_GREY] * 3)
    assert not np.allclose(colours[1], LIGHT_GREY)


def test_members_of_one_body_share_its_palette_colour():
    # Ids 3 and 12 are 9 apart: the palette (tab10 without grey) is cycled, 3 % 9 = 12 % 9.
    colours = particle_colours(np.array([3, -1, 12, 3, 3, 5]))
    tab10_red = to_rgba("tab:red")  # tab10's colour 3
    for member in (0, 2, 3, 4):
        np.testing.assert_array_equal(colours[member], tab10_red)
    np.testing.assert_array_equal(colours[5], to_rgba("tab:brown"))  # tab10's colour 5


def test_consecutive_bodies_differ_and_the_palette_cycles():
    colours = aggregate_colours(np.arange(40, 40 + 2 * PALETTE_SIZE))
    first, second = colours[:PALETTE_SIZE], colours[PALETTE_SIZE:]
    np.testing.assert_array_equal(first, second)
    distances = np.linalg.norm(first[:, None, :3] - first[None, :, :3], axis=-1)
    assert distances[np.triu_indices(PALETTE_SIZE, 1)].min() > 0.15


def test_no_body_looks_free():
    distance = np.linalg.norm(aggregate_colours(IDS)[:, :3] - np.array(LIGHT_GREY[:3]), axis=1)
    assert distance.min() > 0.3
    assert to_rgba("tab:gray") not in [to_rgba(c) for c in AGGREGATE_PALETTE]


def test_negative_ids_are_not_aggregates():
    with pytest.raises(ValueError, match="aggregate ids must be >= 0"):
        aggregate_colours(np.array([2, -1]))

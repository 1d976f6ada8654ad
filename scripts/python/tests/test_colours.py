"""ringpatch.colours: free particles green, aggregates in distinct, stable, non-green colours."""
import numpy as np
import pytest
from matplotlib.colors import rgb_to_hsv, to_rgba

from ringpatch.colours import FREE_COLOUR, GREEN_HUES, aggregate_colours, particle_colours

IDS = np.arange(1000)


def test_free_particles_get_the_free_colour():
    colours = particle_colours(np.array([-1, 5, -1]))
    np.testing.assert_array_equal(colours[[0, 2]], [to_rgba(FREE_COLOUR)] * 2)
    assert not np.allclose(colours[1], to_rgba(FREE_COLOUR))


def test_aggregate_colours_are_never_green():
    hue = rgb_to_hsv(aggregate_colours(IDS)[:, :3])[:, 0]
    assert np.all((hue < GREEN_HUES[0]) | (hue > GREEN_HUES[1]))
    distance = np.linalg.norm(aggregate_colours(IDS)[:, :3] - to_rgba(FREE_COLOUR)[:3], axis=1)
    assert distance.min() > 0.3


def test_aggregate_colour_depends_only_on_its_id():
    alone = aggregate_colours(np.array([7]))[0]
    among_others = particle_colours(np.array([3, -1, 7, 7, 900]))
    np.testing.assert_array_equal(among_others[2], alone)
    np.testing.assert_array_equal(among_others[3], alone)
    assert not np.array_equal(among_others[0], alone)


@pytest.mark.parametrize("start", [0, 1, 17, 512, 2**40])
def test_neighbouring_aggregate_ids_are_told_apart(start):
    colours = aggregate_colours(np.arange(start, start + 8))[:, :3]
    distances = np.linalg.norm(colours[:, None] - colours[None, :], axis=-1)
    assert distances[np.triu_indices(8, 1)].min() > 0.2


def test_negative_ids_are_not_aggregates():
    with pytest.raises(ValueError, match="aggregate ids must be >= 0"):
        aggregate_colours(np.array([2, -1]))

"""Monte Carlo sampling into grouped statistics (Algorithm 1's input): which partners a sample
is grouped under."""

import numpy as np
import pytest

import sparsecoord


def _distances(table):
    cells = np.asarray(table.game.layout.cells)
    own, partner = cells[table.state], cells[table.partner_state]
    return np.abs(own - partner).sum(axis=1)


def _rows(table, mask=None):
    mask = np.ones(len(table.agent), dtype=bool) if mask is None else mask
    return {(int(a), int(s), int(j), int(t)): (float(d), int(n))
            for a, s, j, t, d, n, keep in zip(table.agent, table.state, table.partner, table.partner_state,
                                              table.degree, table.samples, mask) if keep and j >= 0}


@pytest.mark.parametrize("variant", ["ddl", "ddl-ni"])
@pytest.mark.parametrize("radius", [0, 1, 2, 3])
def test_samples_are_grouped_only_under_partners_within_the_radius_and_those_groups_are_unchanged(variant, radius):
    game = sparsecoord.make_game("rooms-12x12-a3-s1", rho=0.8, sigma=-10.0)
    everyone = sparsecoord.degrees(game, seed=5, variant=variant, group_radius=-1, sampling_episodes=60)
    near = sparsecoord.degrees(game, seed=5, variant=variant, group_radius=radius, sampling_episodes=60)
    grouped = near.partner >= 0
    assert (_distances(near)[grouped] <= radius).all()
    assert (_distances(everyone)[everyone.partner >= 0] > radius).any()  # the radius leaves something out
    # a group's samples do not depend on which other groups are kept: same degrees, same counts
    assert _rows(near) == _rows(everyone, _distances(everyone) <= radius)


def test_every_partner_is_the_papers_rule_and_the_interaction_radius_the_default():
    for name in ("ddl", "ddl-ni"):
        declared = {p.name: p for p in sparsecoord.get_learner(name).parameters}["group_radius"]
        assert (declared.default, declared.paper) == (2, -1)


def test_a_radius_below_every_partner_is_refused_naming_the_allowed_values():
    with pytest.raises(ValueError, match=r"group_radius.*-1"):
        sparsecoord.degrees("TTG", group_radius=-2)

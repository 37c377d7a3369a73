"""Degree heatmaps with the map over them (paper Figure 3): the overlay's walls, thin walls,
goals and starts are where the layout has them, in the right colours; degrees grouped by one
partner; several games side by side from the command line."""

import numpy as np
import pytest

import sparsecoord
from sparsecoord.cli import main
from sparsecoord.drawing import AGENT_COLOURS, WALL_COLOUR
from sparsecoord.render import thin_walls


@pytest.fixture(scope="module")
def nju_table():
    return sparsecoord.degrees(sparsecoord.make_game("NJU", rho=1.0, sigma=0.0), seed=0, sampling_episodes=100)


# -- cell_map with a partner ------------------------------------------------------------------
def test_cell_map_of_one_partner_keeps_only_that_partners_groups(nju_table):
    table = nju_table
    layout = table.game.layout
    every = table.cell_map(0)
    by_partner = {p: table.cell_map(0, partner=p) for p in (1, 2)}
    walls = np.isnan(every)
    for p, grid in by_partner.items():
        assert np.array_equal(np.isnan(grid), walls)
        expected = np.where(walls, np.nan, 0.0)
        rows = (table.agent == 0) & (table.partner == p)
        for s, d in zip(table.state[rows], table.degree[rows]):
            r, c = layout.cells[s]
            expected[r, c] = max(expected[r, c], d)
        assert np.array_equal(grid, expected, equal_nan=True)
    assert np.array_equal(np.fmax(by_partner[1], by_partner[2]), every, equal_nan=True)
    assert not np.array_equal(by_partner[1], by_partner[2], equal_nan=True)  # the partners differ


def test_cell_map_checks_the_partner(nju_table):
    with pytest.raises(ValueError, match=r"partner must be an agent in \[0, 2\] other than agent 0, got 0"):
        nju_table.cell_map(0, partner=0)
    with pytest.raises(ValueError, match=r"partner must be an integer in \[0, 2\], got 3"):
        nju_table.cell_map(0, partner=3)
    with pytest.raises(ValueError, match="partner"):
        nju_table.cell_map(1, partner=-1)


# -- the overlay ------------------------------------------------------------------------------
def test_map_overlay_has_the_layouts_walls_thin_walls_goals_and_starts():
    from sparsecoord.experiments.plot import map_overlay

    layout = sparsecoord.make_game("TTG").layout
    overlay = map_overlay(layout)
    assert overlay["walls"].shape == (5, 5, 4) and not overlay["walls"][..., 3].any()  # TTG has no walls
    blocked = thin_walls(layout)
    edges = int(blocked[:, :, 1].sum() + blocked[:, :, 3].sum())  # each wall seen from one side: down, right
    assert len(overlay["thin_walls"]) == edges > 0
    goal = layout.cells[layout.goals[0]]
    assert overlay["goals"] == [(int(goal[0]), int(goal[1]), [0, 1])]  # shared
    assert [s[2] for s in overlay["starts"]] == [0, 1]
    tr = map_overlay(sparsecoord.make_game("TR").layout)
    assert tr["walls"][0, 0, 3] == 1.0 and tr["walls"][0, 1, 3] == 0.0  # row 0 is '#1.#.2#'
    assert np.allclose(tr["walls"][0, 0, :3], np.asarray(WALL_COLOUR) / 255.0) and tr["thin_walls"] == []


def rendered(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[..., :3]


def pixel(fig, ax, image, x, y):
    """The RGB of data point (x, y) of ``ax`` in the drawn figure ``image``."""
    px, py = ax.transData.transform((x, y))
    return tuple(int(v) for v in image[int(round(image.shape[0] - py)), int(round(px))])


def test_draw_map_paints_walls_thin_walls_and_goal_outlines_where_they_are():
    plt = pytest.importorskip("matplotlib.pyplot")
    from sparsecoord.experiments.plot import draw_map

    for name in ("TR", "TTG"):
        layout = sparsecoord.make_game(name).layout
        grid = np.full((layout.rows, layout.cols), np.nan)
        grid[layout.cells[:, 0], layout.cells[:, 1]] = 0.5
        fig, ax = plt.subplots(figsize=(4, 4), dpi=100)
        ax.imshow(np.ma.masked_invalid(grid), cmap="viridis", vmin=0, vmax=1, interpolation="nearest")
        draw_map(ax, layout, cell_points=40.0)
        image = rendered(fig)
        floor = pixel(fig, ax, image, 2.0, 2.0 if name == "TR" else 4.0)
        assert floor != WALL_COLOUR
        if name == "TR":
            assert pixel(fig, ax, image, 0.0, 0.0) == WALL_COLOUR  # a wall cell's centre
            assert pixel(fig, ax, image, 3.0, 0.2) == WALL_COLOUR
            gr, gc = layout.cells[layout.goals[0]]
            edge = pixel(fig, ax, image, gc, gr - 0.44)  # the top side of agent 1's goal outline
            assert np.abs(np.subtract(edge, AGENT_COLOURS[0])).max() <= 30, edge
        else:
            blocked = thin_walls(layout)
            r, c = np.argwhere(blocked[:, :, 1])[0]  # a wall under (r, c)
            assert pixel(fig, ax, image, c, r + 0.5) == WALL_COLOUR
            assert pixel(fig, ax, image, c, r + 0.3) != WALL_COLOUR  # only on the edge
            open_r = next(k for k in range(layout.rows - 1) if not blocked[k, c, 1])
            assert pixel(fig, ax, image, c, open_r + 0.5) != WALL_COLOUR
        plt.close(fig)


def colour_pixels(image, colour, tolerance):
    return int((np.abs(image.astype(int) - np.asarray(colour)).max(axis=-1) <= tolerance).sum())


def test_degree_heatmap_png_shows_the_map(tmp_path):
    pytest.importorskip("matplotlib")
    from PIL import Image

    from sparsecoord.experiments.plot import degree_heatmap

    table = sparsecoord.degrees(sparsecoord.make_game("TR", rho=1.0, sigma=0.0), seed=0, sampling_episodes=30)
    path = tmp_path / "tr.png"
    degree_heatmap(table.game, table.cell_map(0), path, title="TR")
    with Image.open(path) as png:
        image = np.asarray(png.convert("RGB"))
    walls = colour_pixels(image, WALL_COLOUR, 6)
    assert walls > 13 * 40 * 40  # TR's 13 wall cells, each more than 40 x 40 pixels
    for agent in (0, 1):  # each goal's outline and tags
        assert colour_pixels(image, AGENT_COLOURS[agent], 12) > 100, agent


def test_degree_heatmaps_need_panels_of_the_maps_shape(tmp_path):
    from sparsecoord.experiments.plot import degree_heatmaps

    game = sparsecoord.make_game("TR")
    with pytest.raises(ValueError, match="panels must hold at least one"):
        degree_heatmaps([], tmp_path / "x.png")
    with pytest.raises(ValueError, match=r"panels\[0\]: the grid must have the shape of TR's map \(7, 7\)"):
        degree_heatmaps([(game, np.zeros((3, 3)), "TR")], tmp_path / "x.png")


# -- the command line -------------------------------------------------------------------------
def test_degree_of_several_games_writes_one_figure_and_a_csv_each(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    from PIL import Image

    single, several = tmp_path / "one.png", tmp_path / "fig3.png"
    assert main(["degree", "TTG", "--out", str(single), "--set", "sampling_episodes=20"]) == 0
    capsys.readouterr()
    assert main(["degree", "TTG,TR,HG", "--out", str(several), "--set", "sampling_episodes=20"]) == 0
    out = capsys.readouterr().out
    csvs = [tmp_path / f"fig3_{name}.csv" for name in ("TTG", "TR", "HG")]
    assert f"wrote {several} and {', '.join(map(str, csvs))}" in out
    assert out.count("largest model difference degree per cell, agent 1 (") == 3
    for name, csv in zip(("TTG", "TR", "HG"), csvs):
        assert f"({name}, rho 1.0" in out
        lines = csv.read_text().splitlines()
        assert lines[0].startswith("agent,state,row,col,partner") and len(lines) > 1
    assert not (tmp_path / "fig3.csv").exists()
    with Image.open(single) as one, Image.open(several) as three:
        assert three.width > 2 * one.width and three.height >= one.height * 0.8


def test_degree_partner_is_one_based_and_checked(tmp_path, capsys):
    assert main(["degree", "NJU", "--agent", "2", "--partner", "3", "--set", "sampling_episodes=20"]) == 0
    assert "agent 2 grouped by agent 3 (NJU" in capsys.readouterr().out
    assert main(["degree", "NJU", "--partner", "1"]) == 2
    assert "--partner must be an integer in 1..3 other than --agent 1, got 1" in capsys.readouterr().err
    assert main(["degree", "TTG,NJU", "--partner", "3"]) == 2  # TTG has 2 agents
    assert "--partner must be an integer in 1..2" in capsys.readouterr().err
    assert main(["degree", "TTG,,HG"]) == 2
    assert "empty name between commas" in capsys.readouterr().err
    pytest.importorskip("matplotlib")
    assert main(["degree", "TTG", "--partner", "2", "--out", str(tmp_path), "--set", "sampling_episodes=20"]) == 0
    assert (tmp_path / "degree_TTG_agent1_partner2.png").is_file()
    assert (tmp_path / "degree_TTG_agent1_partner2.csv").is_file()


# -- the two statistics of Figure 3 -----------------------------------------------------------
@pytest.mark.parametrize("name", ["TTG", "ISR", "NJU"])
def test_the_ungrouped_degree_pools_every_sample_of_a_state(name):
    """Each of agent i's samples falls in at most one group (j, s_j) per partner j (none once
    j is at its goal: an absorbed partner influences nothing), so the grouped samples of one
    partner, summed over its states, are at most the pooled samples of s_i, and all of them
    while no agent has arrived. Under the paper's rule, which groups a sample under every
    partner (group_radius -1)."""
    table = sparsecoord.degrees(sparsecoord.make_game(name, rho=0.8), seed=4, sampling_episodes=60, group_radius=-1)
    pooled = table.ungrouped
    assert len(pooled["degree"]) > 0 and np.all(pooled["degree"] >= 0)
    for agent, state, samples in zip(pooled["agent"], pooled["state"], pooled["samples"]):
        partner = (agent + 1) % table.game.n_agents
        rows = (table.agent == agent) & (table.state == state) & (table.partner == partner)
        assert table.samples[rows].sum() <= samples
    totals = [table.samples[(table.agent == a) & (table.partner == (a + 1) % table.game.n_agents)].sum()
              for a in range(table.game.n_agents)]
    pooled_totals = [pooled["samples"][pooled["agent"] == a].sum() for a in range(table.game.n_agents)]
    assert 0.5 * sum(pooled_totals) < sum(totals) <= sum(pooled_totals)
    peak = table.peak(0, "ungrouped")
    assert peak == np.nanmax(table.cell_map(0, statistic="ungrouped"))
    assert peak == pooled["degree"][pooled["agent"] == 0].max()
    assert table.peak(0) == np.nanmax(table.cell_map(0))


def test_the_statistic_is_checked_and_reaches_the_command_line(tmp_path, capsys):
    table = sparsecoord.degrees("TTG", seed=1, sampling_episodes=20)
    with pytest.raises(ValueError, match="statistic must be one of 'grouped', 'ungrouped'"):
        table.cell_map(0, statistic="pooled")
    with pytest.raises(ValueError, match="partner applies to the grouped statistic only"):
        table.cell_map(0, partner=1, statistic="ungrouped")
    out = tmp_path / "pooled.png"
    assert main(["degree", "TTG", "--rho", "1", "--sigma", "0", "--statistic", "ungrouped", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "every sample pooled (ungrouped)" in printed and out.exists()
    header = (tmp_path / "pooled.csv").read_text().splitlines()[0]
    assert header == "agent,state,row,col,degree,samples,actions"
    assert main(["degree", "NJU", "--statistic", "ungrouped", "--partner", "2"]) == 2
    assert "--partner needs --statistic grouped" in capsys.readouterr().err

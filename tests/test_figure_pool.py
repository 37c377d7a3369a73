"""Figures drawn in a helper process and in this one (sparsecoord.experiments.figure_pool): the
same PNG bytes as drawing them one after another here, whichever process draws which; kept
figures are not drawn again; a helper's error or death does not lose a figure."""

import os
import signal

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import sparsecoord  # noqa: E402
from sparsecoord.experiments import figure_pool, plot  # noqa: E402
from sparsecoord.experiments.figure_pool import FigureDrawer, open_drawer  # noqa: E402


def _series(seed, learners=("ddl", "cq", "mtga"), runs=3, episodes=600, agents=2):
    rng = np.random.default_rng(seed)
    return {name: [np.cumsum(rng.normal(0.01, 0.1, size=(episodes, agents)), axis=0) for _ in range(runs)]
            for name in learners}


def _figures(folder, count=8):
    """Learning-curve figures of different shapes and labels, and one heatmap of two panels."""
    figures = [plot.curve_figure(_series(k, runs=1 + k % 3, agents=2 + k % 2), folder / f"curves{k}.png",
                                 title=f"figure {k}", window=5 + 10 * k, agent=None if k % 2 else 1,
                                 prefix=(50.0, "sampling") if k % 3 == 0 else None) for k in range(count)]
    tables = [sparsecoord.degrees(sparsecoord.make_game(name, rho=1.0, sigma=0.0), seed=0, sampling_episodes=20)
              for name in ("TR", "TTG")]
    figures.insert(1, plot.heatmap_figure([(t.game, t.cell_map(0), t.game.name) for t in tables],
                                          folder / "heatmaps.png", title="two maps"))
    return figures


def _drawn(drawer, figures):
    for figure in figures:
        drawer.submit(figure)
    drawer.finish()
    return {figure.path.name: figure.path.read_bytes() for figure in figures}


@pytest.mark.parametrize("forked", [True, False] if figure_pool.can_fork() else [False])  # fork: Linux
def test_figures_drawn_by_a_helper_and_this_process_are_the_bytes_of_serial_drawing(tmp_path, monkeypatch, forked):
    monkeypatch.setattr(figure_pool, "can_fork", lambda: forked)
    (tmp_path / "serial").mkdir()
    (tmp_path / "parallel").mkdir()
    serial = _drawn(FigureDrawer(0), _figures(tmp_path / "serial"))
    with open_drawer(1) as drawer:
        assert drawer._executor._mp_context.get_start_method() == ("fork" if forked else "spawn")
        parallel = _drawn(drawer, _figures(tmp_path / "parallel"))
        # finish came at once: the helper drew what it had taken, this process all the others
        assert 1 <= drawer.drawn_here < len(parallel)
    assert serial.keys() == parallel.keys()
    for name in serial:
        assert serial[name] == parallel[name], name


def test_the_serial_drawer_draws_what_arps_learning_curves_draws(tmp_path):
    series = _series(11)
    plot.arps_learning_curves(series, tmp_path / "direct.png", title="t", window=30, agent=0)
    figure = plot.curve_figure(series, tmp_path / "drawer.png", title="t", window=30, agent=0)
    _drawn(FigureDrawer(0), [figure])
    assert (tmp_path / "direct.png").read_bytes() == (tmp_path / "drawer.png").read_bytes()


def test_a_figure_drawn_from_the_same_inputs_is_not_handed_over_again(tmp_path):
    figures = _figures(tmp_path, count=3)
    _drawn(FigureDrawer(0), figures)
    stamps = {f.path: f.path.stat().st_mtime_ns for f in figures}
    with open_drawer(1) as drawer:
        _drawn(drawer, _figures(tmp_path, count=3))
        assert drawer.drawn_here == 0
    assert {f.path: f.path.stat().st_mtime_ns for f in figures} == stamps


def test_a_helpers_error_is_raised_by_finish(tmp_path):
    missing = tmp_path / "no such folder" / "x.png"
    with pytest.raises(OSError, match="cannot write"):
        with open_drawer(1) as drawer:
            drawer.submit(plot.curve_figure(_series(3), missing, title="t", window=5))
            drawer.finish()


def test_figures_are_drawn_here_when_the_helper_dies(tmp_path):
    (tmp_path / "serial").mkdir()
    (tmp_path / "orphaned").mkdir()
    serial = _drawn(FigureDrawer(0), _figures(tmp_path / "serial", count=4))
    with open_drawer(1) as drawer:
        helper = next(iter(drawer._executor._processes.values()))
        os.kill(helper.pid, signal.SIGKILL)
        helper.join(timeout=10)
        orphaned = _drawn(drawer, _figures(tmp_path / "orphaned", count=4))
    assert orphaned == serial


def test_a_negative_helper_count_is_refused():
    with pytest.raises(ValueError, match="helpers must be an integer >= 0, got -1"):
        FigureDrawer(-1)


def test_the_command_draws_with_no_more_processes_than_it_may_use():
    """--workers bounds the figures' helpers too: one worker draws everything in this process."""
    assert figure_pool.drawing_helpers(1) == 0
    assert figure_pool.drawing_helpers(2) == min(2, figure_pool.cpu_count()) - 1
    assert figure_pool.drawing_helpers(None) == figure_pool.cpu_count() - 1
    assert figure_pool.drawing_helpers(10_000) == figure_pool.cpu_count() - 1

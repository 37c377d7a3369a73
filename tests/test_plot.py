"""Figures (sparsecoord.experiments.plot): one reused canvas for the learning curves that draws
the pixels a new figure draws, and figures kept when what they are drawn from has not changed."""

import numpy as np
import pytest

pytest.importorskip("matplotlib")
from PIL import Image  # noqa: E402  (matplotlib depends on Pillow)

from sparsecoord.experiments import plot  # noqa: E402


def _pixels(path):
    with Image.open(path) as image:
        return np.asarray(image.convert("RGBA"))


def _series(seed, learners=("ddl", "cq"), runs=3, episodes=400, agents=2):
    rng = np.random.default_rng(seed)
    return {name: [np.cumsum(rng.normal(0.01, 0.1, size=(episodes, agents)), axis=0) for _ in range(runs)]
            for name in learners}


def _drawn_on_a_new_figure(series, path, *, title, window, agent=None, prefix=None, x_label="episode"):
    """The reference: the plot drawn as it was before the canvas was shared, on a new pyplot
    figure of its own (the calls of the previous release's arps_learning_curves)."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for learner, runs in series.items():
        points, mean, std = plot.smoothed_band(runs, window, agent)
        every = max(1, -(-len(points) // plot.MAX_CURVE_POINTS))
        points, mean, std = points[::every], mean[::every], std[::every]
        (line,) = ax.plot(points, mean, label=f"{learner} ({len(runs)} runs)", linewidth=1.2)
        ax.fill_between(points, mean - std, mean + std, color=line.get_color(), alpha=0.2, linewidth=0)
    if prefix is not None and prefix[0] > 0:
        ax.axvspan(-prefix[0], 0, color="grey", alpha=0.15, linewidth=0, label=prefix[1])
    ax.set_xlabel(x_label)
    ax.set_ylabel(f"ARPS (moving average over {window} episodes)")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    handles, _ = ax.get_legend_handles_labels()
    band = Patch(facecolor="grey", alpha=0.2, label="shaded: ±1 std over runs")
    ax.legend(handles=handles + [band], fontsize=8, loc="lower right")
    fig.subplots_adjust(left=0.11, right=0.97, bottom=0.12, top=0.92)
    fig.savefig(path, dpi=120)
    plt.close(fig)


PLOTS = [dict(series=_series(1), title="a", window=50),
         dict(series=_series(2, ("ddl", "ddl-ni", "cq", "mtga"), episodes=3_000), title="b: four learners",
              window=100, agent=1),
         dict(series=_series(3, ("mtga",), runs=1, agents=4), title="c", window=5, prefix=(200.0, "sampling")),
         dict(series={"ddl": [np.full((50, 2), 2.5)] * 2}, title="d: flat", window=1)]


def test_the_reused_canvas_draws_the_pixels_of_a_new_figure_whatever_came_before(tmp_path):
    order = [0, 1, 2, 3, 1, 0, 3, 2]  # each plot after different ones
    for step, k in enumerate(order):
        got, expected = tmp_path / f"got{step}.png", tmp_path / f"expected{step}.png"
        plot.arps_learning_curves(**PLOTS[k], path=got)
        _drawn_on_a_new_figure(**PLOTS[k], path=expected)
        assert np.array_equal(_pixels(got), _pixels(expected)), f"plot {k} at step {step}"


def test_a_figure_drawn_from_the_same_inputs_is_kept_and_any_change_draws_it_again(tmp_path):
    path = tmp_path / "curves.png"
    plot.arps_learning_curves(_series(4), path, title="t", window=20)
    first = path.stat().st_mtime_ns, path.read_bytes()
    first_pixels = _pixels(path)
    plot.arps_learning_curves(_series(4), path, title="t", window=20)
    assert (path.stat().st_mtime_ns, path.read_bytes()) == first  # not written again
    changed = [dict(series=_series(5)), dict(title="t2"), dict(window=21), dict(agent=0)]
    for change in changed:
        arguments = {"series": _series(4), "title": "t", "window": 20, **change}
        plot.arps_learning_curves(path=path, **arguments)
        other = tmp_path / "fresh.png"
        other.unlink(missing_ok=True)
        plot.arps_learning_curves(path=other, **arguments)
        assert np.array_equal(_pixels(path), _pixels(other)), change
        plot.arps_learning_curves(_series(4), path, title="t", window=20)  # back to the first: drawn again
        assert np.array_equal(_pixels(path), first_pixels)


def test_a_damaged_or_foreign_file_is_drawn_over(tmp_path):
    path = tmp_path / "curves.png"
    path.write_bytes(b"not a png")
    plot.arps_learning_curves(_series(6), path, title="t", window=10)
    digest = Image.open(path).info[plot.DIGEST_KEY]
    assert plot.already_drawn(path, digest) and not plot.already_drawn(path, "0" * 64)
    assert not plot.already_drawn(tmp_path / "missing.png", digest)
    svg = tmp_path / "curves.svg"  # other formats carry no digest: always drawn
    plot.arps_learning_curves(_series(6), svg, title="t", window=10)
    assert not plot.already_drawn(svg, digest) and svg.read_text().startswith("<?xml")


def test_the_digest_tells_arrays_apart_by_value_dtype_and_shape():
    base = plot.figure_digest("x", np.arange(4.0))
    assert base == plot.figure_digest("x", np.arange(4.0))
    for other in (plot.figure_digest("x", np.arange(4.0) + 1e-12), plot.figure_digest("x", np.arange(4)),
                  plot.figure_digest("x", np.arange(4.0).reshape(2, 2)), plot.figure_digest("y", np.arange(4.0))):
        assert other != base


@pytest.mark.parametrize("seed", range(12))
def test_a_band_smoothed_at_every_kth_episode_holds_the_numbers_of_every_episode_then_picked(seed):
    rng = np.random.default_rng(seed)
    runs = [rng.normal(size=(int(rng.integers(30, 3_000)), 3)) * 10.0 ** rng.integers(-3, 4)
            for _ in range(int(rng.integers(1, 11)))]
    window, every = int(rng.integers(1, 200)), int(rng.integers(1, 12))
    agent = None if seed % 2 else int(rng.integers(0, 3))
    points, mean, std = plot.smoothed_band(runs, window, agent)
    picked = plot.smoothed_band(runs, window, agent, every)
    for whole, part in zip((points, mean, std), picked):
        assert np.array_equal(whole[::every], part)  # bit for bit, not approximately
    smoothed = plot.moving_average(np.stack([np.asarray(r)[: len(points)].mean(axis=1) if agent is None
                                             else np.asarray(r)[: len(points), agent] for r in runs]), window)
    assert np.array_equal(mean, smoothed.mean(axis=0))


@pytest.mark.parametrize("inches", [(6.4, 4.0), (5.35, 3.05), (4.1, 2.5), (7.77, 3.333)])
def test_a_figure_is_saved_with_the_pixels_of_matplotlibs_own_png_whatever_its_size(tmp_path, inches):
    """Sizes that are not whole pixels at 120 dpi: the PNG holds what matplotlib renders."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=inches)
    ax.imshow(np.arange(12.0).reshape(3, 4))
    ax.set_title("a title")
    fig.savefig(tmp_path / "matplotlib.png", dpi=120)
    plot._save(plt, fig, tmp_path / "ours.png", digest="d" * 64)
    assert np.array_equal(_pixels(tmp_path / "ours.png"), _pixels(tmp_path / "matplotlib.png"))
    with Image.open(tmp_path / "ours.png") as image:
        assert image.info[plot.DIGEST_KEY] == "d" * 64


def test_a_matplotlib_that_writes_its_pixels_as_bytes_saves_through_pillow_the_same_pixels(tmp_path, monkeypatch):
    import matplotlib.pyplot as plt

    def flat(self, data):
        self.rgba = np.frombuffer(bytes(data), dtype=np.uint8)
        return self.rgba.nbytes

    monkeypatch.setattr(plot._RenderedPixels, "write", flat)
    fig, ax = plt.subplots(figsize=(3.0, 2.0))
    ax.plot([0, 1], [1, 0])
    fig.savefig(tmp_path / "matplotlib.png", dpi=120)
    plot._save(plt, fig, tmp_path / "ours.png", digest="e" * 64)
    assert np.array_equal(_pixels(tmp_path / "ours.png"), _pixels(tmp_path / "matplotlib.png"))
    with Image.open(tmp_path / "ours.png") as image:
        assert image.info[plot.DIGEST_KEY] == "e" * 64

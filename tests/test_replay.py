"""`sparsecoord replay` (sparsecoord.replay): a learned greedy policy played and drawn, from a
fresh training or from a stored bench run."""

import numpy as np
import pytest
from PIL import Image

import sparsecoord
from sparsecoord import make_game, train
from sparsecoord.cli import main
from sparsecoord.drawing import AGENT_COLOURS, cell_box
from sparsecoord.replay import keeps_policy, moments

QUICK = ["--episodes", "300", "--rho", "0.8"]


def test_replay_prints_frames_and_an_episode_summary(capsys):
    assert main(["replay", "ddl", "ISR", *QUICK, "--play", "2"]) == 0
    out = capsys.readouterr().out
    assert out.count("episode 1: ") == 1 and out.count("episode 2: ") == 1
    assert "goals reached: agent 1 at step" in out and "collisions" in out
    assert "#" in out and "\x1b[" not in out  # piped: plain frames


def test_quiet_replay_of_a_plugin_free_learner_prints_summaries_only(capsys):
    assert main(["replay", "iql", "TTG", *QUICK, "--quiet", "--play", "3"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(":")[0] for line in lines] == ["episode 1", "episode 2", "episode 3"]


def test_replay_writes_a_gif_with_one_frame_per_moment(tmp_path, capsys):
    out = tmp_path / "ddl.gif"
    assert main(["replay", "ddl", "ISR", *QUICK, "--quiet", "--out", str(out), "--cell", "16"]) == 0
    text = capsys.readouterr().out
    steps = int(text.split(": ")[1].split(" steps")[0])
    with Image.open(out) as gif:
        assert gif.n_frames == steps + 1  # the start and every step
        first = np.asarray(gif.convert("RGB"))
    game = make_game("ISR")
    for agent, start in enumerate(game.starts):
        top, left, bottom, right = cell_box(game.layout, start, cell=16)
        centre = first[(top + bottom) // 2, (left + right) // 2]
        assert np.abs(centre.astype(int) - AGENT_COLOURS[agent]).max() <= 40  # GIF palette rounding


def test_long_episodes_are_cut_to_max_frames_ending_on_the_last():
    game = make_game("CMU", rho=0.8, sigma=-10.0)
    result = train("ddl", game, seed=2, episodes=300, eval_episodes=0)
    episode = result.policy.play(game)[0]
    shown = list(moments(result.policy, episode, max_frames=10))
    assert len(shown) == 10 and shown[-1]["step"] == episode.steps and shown[0]["step"] == 0
    assert shown[-1]["positions"] == [int(s) for s in episode.states[-1]]
    assert all(set(m["coordinated"][0]) == result.policy.coordinated_states(0) for m in shown)


def test_replay_of_a_stored_run_writes_a_strip(tmp_path, capsys):
    assert main(["bench", "--learners", "cq", "--games", "ISR", "--runs", "1", "--episodes", "200",
                 "--eval-episodes", "5", "--workers", "1", "--no-report", "--progress", "0", "--keep-policies",
                 "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    strip = tmp_path / "cq.png"
    assert main(["replay", str(tmp_path), "cq/ISR/stochastic/0", "--quiet", "--out", str(strip),
                 "--max-frames", "8", "--cell", "12"]) == 0
    assert "wrote " in capsys.readouterr().out
    with Image.open(strip) as image:
        single = cell_box(make_game("ISR").layout, 0, cell=12)
        assert image.size[0] > 4 * (single[3] - single[1])  # several frames side by side


def test_replay_errors_are_one_line(tmp_path, capsys):
    assert main(["replay", str(tmp_path), "ddl/TTG/stochastic/0"]) == 2
    assert "holds no successful run 'ddl/TTG/stochastic/0'" in capsys.readouterr().err
    assert main(["replay", "ddl", "ISR", *QUICK, "--out", str(tmp_path / "x.jpg")]) == 2
    assert "--out must end in .gif" in capsys.readouterr().err
    assert main(["replay", "ddl", "ISR", "--play", "0"]) == 2
    assert "--play must be an integer in [1, 10000], got 0" in capsys.readouterr().err


# -- learners written in Python ---------------------------------------------------------------------
def table(game, episodes):
    """Episodes that took one step and reached nothing (the contract's fields)."""
    rows = {k: np.zeros((episodes, game.n_agents)) for k in ("reward", "collisions", "reached")}
    return {"length": np.ones(episodes, dtype=np.int64), "steps": np.ones((episodes, game.n_agents)), **rows}


class Untabled(sparsecoord.Learner):
    """Plays at random and keeps no policy; counts its learning episodes (they must not start)."""

    name = "test-untabled"
    learned = []

    def run(self, game, *, seed, episodes, eval_episodes, params):
        if episodes:
            Untabled.learned.append(episodes)
        return sparsecoord.RunResult(self.name, game.name, seed, dict(params), table(game, episodes),
                                     table(game, eval_episodes), {"augmented_states": [0] * game.n_agents})


class Tabled(Untabled):
    """The same, keeping the greedy policy of a table that moves right."""

    name = "test-tabled"

    def run(self, game, *, seed, episodes, eval_episodes, params):
        result = super().run(game, seed=seed, episodes=episodes, eval_episodes=0, params=params)
        q = np.zeros((game.n_agents, game.n_states[0], 4))
        q[:, :, 3] = 1.0
        result.policy = sparsecoord.Policy.from_q_tables(game, q, learner=self.name, evaluation_seed=seed)
        result.evaluation = result.policy.evaluate(game, episodes=eval_episodes)
        return result


class Plugin:
    @sparsecoord.hookimpl
    def register_learners(self, register):
        register(Untabled)
        register(Tabled)


@pytest.fixture
def python_learners(fresh_plugins):
    name = sparsecoord.register_plugin(Plugin(), name="replay-test")
    Untabled.learned.clear()
    yield
    sparsecoord.unregister_plugin(name)


def test_a_learner_that_keeps_no_policy_is_refused_before_it_trains(python_learners, capsys):
    assert main(["replay", "test-untabled", "TTG", "--episodes", "100000", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "learner 'test-untabled' keeps no policy to replay" in err
    assert "Policy.from_q_tables(game, local_q, joint)" in err and "docs/replay.md" in err
    assert "only core learners" not in err
    assert Untabled.learned == []  # refused up front: no learning episode was played


def test_a_python_learners_kept_policy_replays_on_the_command_line(python_learners, capsys):
    assert main(["replay", "test-tabled", "TTG", "--episodes", "50", "--rho", "1", "--max-steps", "40",
                 "--quiet", "--play", "2"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(":")[0] for line in lines] == ["episode 1", "episode 2"]
    assert all(line.startswith("episode 1: 40 steps") or line.startswith("episode 2: 40 steps") for line in lines)
    assert Untabled.learned == [50]
    # keeps_policy asks a learner that is not a core learner with a run of no episodes
    game = make_game("TTG")
    assert keeps_policy("test-tabled", game) and not keeps_policy("test-untabled", game)
    assert keeps_policy("ddl", game) and Untabled.learned == [50]


def test_the_example_plugins_learner_replays(with_example, capsys):
    assert main(["replay", "py-iql", "CORRIDORS", "--episodes", "200", "--quiet", "--play", "2"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(":")[0] for line in lines] == ["episode 1", "episode 2"]
    # the replay's first episode is the run's first evaluation episode
    game = make_game("CORRIDORS")
    result = train("py-iql", game, seed=0, episodes=200, eval_episodes=2)
    assert lines[0].startswith(f"episode 1: {result.evaluation['length'][0]} steps")

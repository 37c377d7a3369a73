"""The two presets (sparsecoord.presets, Param.paper): ``paper`` runs every rule as the
paper writes it, ``default`` our departures, each named with its reason and measured effect;
both reach every command and every record."""

import json

import numpy as np
import pytest

import sparsecoord
from sparsecoord.cli import main
from sparsecoord.experiments.store import ResultsStore
from sparsecoord.params import SAME, Param, resolve
from sparsecoord.plugins import registry
from sparsecoord.presets import GAME_OPTIONS, departures, game_options

PAPER_LEARNERS = ("ddl", "ddl-ni", "cq", "mtga")


def parameters(name):
    return registry().learners[name].learner.parameters


def test_the_paper_preset_takes_each_parameters_paper_value():
    for name in PAPER_LEARNERS:
        declared = parameters(name)
        paper = resolve(name, declared, {}, "paper")
        assert paper == {p.name: (p.default if p.paper is SAME else p.paper) for p in declared}
        assert resolve(name, declared, {}) == {p.name: p.default for p in declared}


def test_the_papers_rules_are_the_ones_it_writes_down():
    ddl = resolve("ddl", parameters("ddl"), {}, "paper")
    literal = (ddl["reidentify_every"], ddl["coordinate_collisions"], ddl["local_target"], ddl["augmented_init"],
               ddl["average_last"], ddl["tau"], ddl["sampling_episodes"])
    assert literal == (0, False, "augmented", "zero", 0.0, 0.2, 500)
    assert resolve("mtga", parameters("mtga"), {}, "paper")["tau"] == 0.2
    assert resolve("ddl-ni", parameters("ddl-ni"), {}, "paper")["sampling_epsilon"] == 0.9999


def test_every_departure_says_why_and_what_it_was_measured_to_change():
    found = departures((name, parameters(name)) for name in PAPER_LEARNERS)
    assert {(d.owner, d.name) for d in found} >= {("mtga", "tau"), ("ddl", "reidentify_every"),
                                                 ("ddl", "local_target"), ("ddl-ni", "coordinate_collisions")}
    assert all(d.why and d.effect and d.default != d.paper for d in found)
    with pytest.raises(ValueError, match="needs why= and effect="):
        Param("x", 1, "int", "a count", paper=2)
    with pytest.raises(ValueError, match="its paper value is not allowed"):
        Param("x", 1, "int", "a count", low=0, paper=-1, why="w", effect="e")


def test_a_preset_is_checked_and_given_values_win():
    with pytest.raises(ValueError, match="preset must be one of 'default', 'paper', got 'papers'"):
        resolve("ddl", parameters("ddl"), {}, "papers")
    assert resolve("ddl", parameters("ddl"), {"reidentify_every": 100}, "paper")["reidentify_every"] == 100


def test_game_options_have_both_readings():
    assert set(game_options("paper")) == {option.name for option in GAME_OPTIONS}
    game = sparsecoord.make_game("ISR", preset="paper", rho=0.8)
    assert game.options["rho"] == 0.8
    layouts = ("goal_reward", "collisions")  # "the layout's": the game reports what the layout gives
    assert all(game.options[option.name] == option.value("paper")
               for option in GAME_OPTIONS if option.name not in layouts + ("rho",))
    with pytest.raises(ValueError, match="preset must be one of"):
        sparsecoord.make_game("ISR", preset="nope")


def test_train_runs_a_preset_and_the_summary_names_it():
    game = sparsecoord.make_game("TTG", rho=0.8)
    paper = sparsecoord.train("ddl", game, seed=3, episodes=50, eval_episodes=5, preset="paper")
    assert paper.summary["preset"] == "paper" and paper.params["reidentify_every"] == 0
    default = sparsecoord.train("ddl", game, seed=3, episodes=50, eval_episodes=5)
    assert default.summary["preset"] == "default" and default.params["reidentify_every"] == 500


def test_params_shows_both_columns_and_each_departures_reason(capsys):
    assert main(["params", "mtga"]) == 0
    out = capsys.readouterr().out
    assert "default" in out and "paper" in out and "with a default that departs from the paper" in out
    tau = next(line for line in out.splitlines() if line.startswith("* tau"))
    assert tau.split()[2:4] == ["0.05", "0.2"]
    assert "departs: the paper does not pin down" in out and "measured: 0.2: 175, 70 and 1,421" in out
    assert main(["params", "ddl", "--json"]) == 0
    rows = {row["name"]: row for row in json.loads(capsys.readouterr().out)["parameters"]}
    assert rows["coordinate_collisions"]["paper"] is False and rows["coordinate_collisions"]["why"]
    assert main(["params"]) == 0
    assert "game rules:" in capsys.readouterr().out


def test_run_and_bench_take_a_preset_and_records_name_it(tmp_path, capsys):
    assert main(["run", "ddl", "TTG", "--episodes", "30", "--eval-episodes", "3", "--preset", "paper",
                 "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["preset"] == "paper" and printed["params"]["average_last"] == 0.0
    assert main(["run", "ddl", "TTG", "--episodes", "30", "--eval-episodes", "3", "--preset", "paper"]) == 0
    assert "episodes, preset paper" in capsys.readouterr().out
    assert main(["bench", "--learners", "ddl", "--games", "TTG", "--runs", "1", "--episodes", "30",
                 "--eval-episodes", "3", "--workers", "1", "--preset", "default,paper", "--out", str(tmp_path),
                 "--progress", "0"]) == 0
    out = capsys.readouterr().out
    records = {r["key"]: r for r in ResultsStore(tmp_path).records()}
    assert set(records) == {"ddl/TTG/stochastic/0", "ddl@paper/TTG/stochastic/0"}
    paper = records["ddl@paper/TTG/stochastic/0"]
    assert paper["preset"] == "paper" and paper["params"]["reidentify_every"] == 0
    assert paper["seed"] == records["ddl/TTG/stochastic/0"]["seed"]  # the same seeds under both presets
    assert "ddl@paper" in out  # the report's tables name the preset
    assert main(["bench", "--learners", "ddl", "--games", "TTG", "--preset", "literal", "--out",
                 str(tmp_path)]) == 2
    assert "--preset must be among default, paper, got literal" in capsys.readouterr().err


def test_replay_and_degree_take_a_preset(tmp_path, capsys):
    assert main(["replay", "ddl", "TTG", "--episodes", "30", "--preset", "paper", "--quiet"]) == 0
    assert "episode 1:" in capsys.readouterr().out
    assert main(["degree", "TTG", "--preset", "paper"]) == 0
    assert "largest model difference degree per cell" in capsys.readouterr().out


def test_a_stored_run_of_the_paper_preset_replays_as_it_was_evaluated(tmp_path, capsys):
    assert main(["bench", "--learners", "ddl", "--games", "ISR", "--runs", "1", "--episodes", "200",
                 "--eval-episodes", "5", "--workers", "1", "--no-report", "--progress", "0", "--keep-policies",
                 "--preset", "paper", "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    record = ResultsStore(tmp_path).finished()["ddl@paper/ISR/stochastic/0"]
    assert main(["replay", str(tmp_path), "ddl@paper/ISR/stochastic/0", "--quiet", "--play", "5"]) == 0
    printed = capsys.readouterr().out.splitlines()
    lengths = [int(line.split(": ")[1].split(" steps")[0]) for line in printed if line.startswith("episode ")]
    # the replay plays the run's own evaluation episodes: each lasts as long as its slowest agent
    per_agent = record["summary"]["steps"]
    assert len(lengths) == 5 and max(per_agent) <= sum(lengths) / 5 <= sum(per_agent)
    assert record["config"]["preset"] == "paper"


# -- the C++ presets are the Python defaults ----------------------------------------------
#: what an embedder calls for each learner (docs/cpp.md): the run and its two named presets
CORE_RUNS = {
    "ddl": ("run_ddl", "DdlConfig", "defaults", "paper"),
    "ddl-ni": ("run_ddl", "DdlConfig", "ni_defaults", "ni_paper"),
    "cq": ("run_cq", "CqConfig", "defaults", "paper"),
    "mtga": ("run_mtga", "MtgaConfig", "defaults", "paper"),
    "iql": ("run_independent", "BaselineConfig", "independent_defaults", "independent_paper"),
    "jsq": ("run_joint", "BaselineConfig", "joint_defaults", "joint_paper"),
}


def core_preset_run(learner, preset, game, seed, episodes, eval_episodes):
    from sparsecoord import core

    run, config_type, defaults, paper = CORE_RUNS[learner]
    config = getattr(getattr(core, config_type), paper if preset == "paper" else defaults)()
    learning = config.learning
    learning.episodes, learning.eval_episodes = episodes, eval_episodes
    config.learning = learning
    return getattr(core, run)(game.core, config, seed)


@pytest.mark.parametrize("preset", ["default", "paper"])
@pytest.mark.parametrize("learner", sorted(CORE_RUNS))
def test_a_core_preset_runs_what_train_runs_under_the_same_name(learner, preset):
    from sparsecoord.results import episode_table, evaluation_summary

    game = sparsecoord.make_game("TTG", rho=0.8, sigma=-10.0, preset=preset)
    raw = core_preset_run(learner, preset, game, 11, 300, 20)
    trained = sparsecoord.train(learner, game, seed=11, episodes=300, eval_episodes=20, preset=preset)
    for table, records in ((trained.curves, raw["learning"]), (trained.evaluation, raw["evaluation"])):
        direct = episode_table(records)
        assert set(direct) == set(table)
        for key in direct:
            np.testing.assert_array_equal(direct[key], table[key], err_msg=f"{learner}/{preset}: {key}")
    summary = evaluation_summary(episode_table(raw["evaluation"]))
    assert summary == {key: trained.summary[key] for key in summary}


def test_a_default_constructed_core_config_is_the_default_preset():
    from sparsecoord import core

    assert _fields(core.DdlConfig()) == _fields(core.DdlConfig.defaults())
    for config_type in ("CqConfig", "MtgaConfig"):
        cls = getattr(core, config_type)
        assert _fields(cls()) == _fields(cls.defaults())
    assert _fields(core.BaselineConfig()) == _fields(core.BaselineConfig.independent_defaults())


def _fields(config):
    """Every field of a core configuration, nested structs flattened ('learning.alpha')."""
    out = {}
    for name in dir(config):
        value = getattr(config, name)
        if name.startswith("_") or callable(value):
            continue
        if type(value).__module__.endswith("_core") and not hasattr(value, "name"):
            out.update({f"{name}.{k}": v for k, v in _fields(value).items()})
        else:
            out[name] = value
    return out

"""What the plugin's CI runs: sparsecoord's conformance kit on the map and the learner this
package registers (``pip install . pytest && pytest tests``; see the README)."""

from sparsecoord.testing import check_game, check_learner


def test_corridors_map() -> None:
    check_game("CORRIDORS")


def test_py_iql_learner() -> None:
    check_learner("py-iql", game="CORRIDORS")


def test_py_iql_on_a_built_in_map() -> None:
    # Budgets are parameters; the command-line checks ran above already.
    check_learner("py-iql", game="TTG", episodes=10, eval_episodes=2, cli=False)

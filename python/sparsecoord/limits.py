"""The documented ranges of what the public API accepts (docs/limits.md).

Every count (episodes, evaluation episodes, sampling and solo episodes, steps per episode,
window sizes, sample minima, re-identification periods) is an integer of at most
``MAX_COUNT``: well inside the core's integer types, and far beyond any run this machine
finishes. Memory grows with what a run observes (episodes played, states visited, rewards
seen), never with a count's value, so a large bound costs nothing until it is used.
"""

MAX_COUNT = 10**9
MAX_SEED = 2**64 - 1  # seeds are unsigned 64-bit integers
#: peak memory of one augmented entry, measured (docs/limits.md): its hash-table node in the
#: core and its copy in the arrays handed to Python, which coexist at the end of a run
PEAK_BYTES_PER_ENTRY = 250
#: the default of every learner's ``max_entries``, the most augmented entries (summed over the
#: agents) a run may create: about 2.5 GB at the peak
DEFAULT_MAX_ENTRIES = 10_000_000
#: peak memory of one grouped sample statistic (s_i, a_i, j, s_j), measured (docs/limits.md)
PEAK_BYTES_PER_GROUP = 105
#: the default of ``max_groups`` (DDL, DDL-NI, MTGA): the most grouped statistics, summed over
#: the agents, that sampling (and continued identification) may keep: about 2 GB
DEFAULT_MAX_GROUPS = 20_000_000
#: the most bytes the arrays of one stored .npz file (a saved run, a run's curves or policy)
#: may inflate to; each member's size is read from the archive's directory before anything is
#: inflated, so a small file that would inflate to gigabytes is refused at once
MAX_ARCHIVE_BYTES = 2**31
#: the largest layout file read (a 4096 x 4096 map, the largest allowed, takes about 16 MiB)
MAX_LAYOUT_BYTES = 64 * 2**20
#: the largest magnitude of a reward (sigma, goal_reward) and of reward_noise's spread: sums
#: over 10^9 steps of 10^9 episodes stay finite (the core's kMaxReward)
MAX_REWARD = 1e12
#: the paper's step limit per episode (§4.1), every game's and protocol's default
DEFAULT_MAX_STEPS = 50_000

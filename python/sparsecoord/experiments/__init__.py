"""The experiment layer, on top of the library's core API (game, layout, learner, params,
results, transport, identification): the paper's protocol (``protocol``), sweeps of runs
(``bench``) over executors (``executors``) into a results directory (``store``) with a
progress display (``progress``), tables (``report``), figures (``plot``), statistics
(``stats``) and the whole of the paper's §4 in one report (``paper``).

Data flows one way: protocol -> bench -> store -> report / paper. The commands that run them
are in ``sparsecoord.commands``; the file helpers shared with the core in ``sparsecoord._files``.
"""

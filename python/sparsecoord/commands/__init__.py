"""The commands of ``sparsecoord``, one module each.

A command module defines ``add_command(commands)``, which adds its sub-parser to argparse's
sub-parsers action and returns it, and ``handle(args)``, which runs the command and returns
its exit status. ``sparsecoord.cli`` registers them in one list and reports their errors;
the options several commands share are in ``options``.
"""

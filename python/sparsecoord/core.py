"""The C++ core as plugin authors and embedders call it: the game engine, every learner's run
and configuration (with its named presets: ``DdlConfig.defaults()``, ``DdlConfig.paper()``,
...), transport and identification. The same API as the C++ headers (docs/cpp.md); the Python
layer above it (``make_game``, ``train``) checks every value and owns the defaults."""

from sparsecoord._core import *  # noqa: F401,F403

"""The ``sparsecoord`` command line.

Every failure is one line on stderr, ``sparsecoord: error: ...`` naming the option or file
at fault, and a non-zero exit status: 2 for an error the message explains (a bad option or
input file, an unwritable path, a full disk, a missing extra), 1 for an unexpected internal
error or an exception inside a third-party learner (the message names the learner and its
plugin: ``plugins.blame_of``), 130 for Ctrl-C, 141 when stdout is a pipe closed early
(``| head``), quietly.
``--debug`` prints the traceback as well.
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
from typing import List, NoReturn, Optional, Tuple

from sparsecoord import plugins
from sparsecoord.budget import EntryLimitExceeded, TimeLimitExceeded
from sparsecoord.commands import (bench, config, degree, demo, listing, new_plugin, params, paper, plot, replay, report,
                                  run, show)
from sparsecoord.text import printable

EXIT_ERROR = 2  # the message says what to change
EXIT_INTERNAL = 1  # a bug, or the machine ran out of memory: --debug shows where
EXIT_INTERRUPTED = 130  # 128 + SIGINT
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, what a C tool killed by the closed pipe reports
MAX_MESSAGE = 300  # characters of an error message on its one line


DESCRIPTION = """Coordinated multi-agent learning for sparse interactions (DDL, DDL-NI, CQ-learning, MTGA).

On an error: one line on stderr, 'sparsecoord: error: ...', and exit status 2 (the message
says what to change), 1 (an internal error or out of memory), 130 (Ctrl-C) or 141 (stdout
closed early, as by '| head'). --debug prints the traceback as well."""


class UsageError(Exception):
    """A command line argparse refused (exit status 2)."""


class Parser(argparse.ArgumentParser):
    """argparse, with its errors as one ``sparsecoord: error:`` line instead of usage text."""

    def error(self, message: str) -> NoReturn:
        moved = [option for option in config.OPTIONS if option in message.split()]
        if moved and self.prog == "sparsecoord":  # `python -m sparsecoord --cmake-dir`, the form before `config`
            raise UsageError(f"{message} (moved: sparsecoord config {moved[0]})")
        raise UsageError(f"{message} (see {self.prog} --help)")


def main(argv: Optional[List[str]] = None) -> int:
    debug = "--debug" in (sys.argv[1:] if argv is None else argv)
    tracebacks = plugins.show_tracebacks(debug)  # a plugin's failing import or hook: its traceback too
    try:
        return _main(argv, debug)
    finally:
        plugins.show_tracebacks(tracebacks)


def _main(argv: Optional[List[str]], debug: bool) -> int:
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        debug = bool(getattr(args, "debug", False))
        if args.version:
            print(f"sparsecoord {version()}")
            return 0
        if not hasattr(args, "handler"):
            commands = ", ".join(_commands(parser))
            raise UsageError(f"no command given; commands: {commands} (see sparsecoord --help)")
        status = args.handler(args) or 0
        sys.stdout.flush()  # a closed pipe shows here rather than at exit
        return status
    except KeyboardInterrupt:
        _report_traceback(debug)
        print("sparsecoord: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError as exc:
        if _stdout_is_broken():
            _silence_stdout()
            return EXIT_BROKEN_PIPE
        return _fail(exc, debug)
    except Exception as exc:
        return _fail(exc, debug)


def _fail(exc: BaseException, debug: bool) -> int:
    status, message = describe_error(exc)
    _report_traceback(debug)
    try:
        print(f"sparsecoord: error: {message}", file=sys.stderr)
    except OSError:  # stderr is gone too: the status is all there is
        pass
    return status


def describe_error(exc: BaseException) -> Tuple[int, str]:
    """(exit status, one-line message) for an exception that ends a command."""
    text = one_line(str(exc))
    if isinstance(exc, UsageError):
        return EXIT_ERROR, text
    blame = plugins.blame_of(exc)
    if blame is not None:  # raised inside a third-party learner: the plugin's bug, whatever the type
        raised = f"{type(exc).__name__}: {text}" if text else type(exc).__name__
        return EXIT_INTERNAL, (f"{one_line(str(blame), 150)} raised {raised} (a bug in that plugin, not in your "
                               "input; run with --debug for the traceback)")
    if isinstance(exc, MemoryError):
        detail = f" ({text})" if text else ""
        return EXIT_INTERNAL, (f"out of memory{detail}; a smaller budget (--episodes, --eval-episodes, "
                               "the game) may fit; --debug shows where")
    if isinstance(exc, OSError):
        return EXIT_ERROR, one_line(_os_message(exc))
    if isinstance(exc, (ValueError, TypeError, ImportError, TimeLimitExceeded, EntryLimitExceeded)):
        return EXIT_ERROR, text or type(exc).__name__
    name = type(exc).__name__
    return EXIT_INTERNAL, f"internal error: {name}{': ' + text if text else ''} (run with --debug for the traceback)"


def one_line(text: str, limit: int = MAX_MESSAGE) -> str:
    """``text`` on one line (whitespace runs collapsed, control characters escaped), cut to
    ``limit`` characters between a list's items or words, '...' marking the cut (mid-word
    only when the last word alone is longer than half the line)."""
    text = printable(" ".join(text.split()))
    if len(text) <= limit:
        return text
    item = text.rfind(", ", 0, limit - 4)  # a list cut between its items
    if item > limit * 2 // 3:
        return text[:item] + ", ..."
    space = text.rfind(" ", 0, limit - 3)
    if space > limit // 2:
        return text[:space].rstrip() + " ..."
    return text[: limit - 3].rstrip() + "..."


def _os_message(exc: OSError) -> str:
    reason = exc.strerror or str(exc)
    if exc.filename is not None:
        where = str(exc.filename) + (f" -> {exc.filename2}" if exc.filename2 is not None else "")
        return f"{where}: {reason}"
    return reason


def _report_traceback(debug: bool) -> None:
    if debug:
        traceback.print_exc()


def _stdout_is_broken() -> bool:
    """Whether stdout is a pipe whose reader is gone (so the BrokenPipeError was ours)."""
    try:
        import select

        poller = select.poll()
        poller.register(sys.stdout.fileno(), select.POLLOUT)
        return any(events & select.POLLERR for _, events in poller.poll(0))
    except (AttributeError, OSError, ValueError):  # no poll, or stdout is no file
        return True


def _silence_stdout() -> None:
    """Points stdout at devnull, so the flush at exit finds no closed pipe to complain about."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (AttributeError, OSError, ValueError):
        pass


def _commands(parser: argparse.ArgumentParser) -> List[str]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return list(action.choices)
    return []


#: every command, in the order ``sparsecoord --help`` lists them
COMMANDS = (listing, params, show, demo, run, degree, bench, report, plot, paper, replay, config, new_plugin)


def version() -> str:
    """The version of the package that runs (``sparsecoord.__version__``, the installed metadata's)."""
    import sparsecoord

    return sparsecoord.__version__


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="sparsecoord", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="store_true", help="print the version of sparsecoord and exit")
    parser.add_argument("--debug", action="store_true",
                        help="on an error, print the traceback as well (also accepted after the command)")
    commands = parser.add_subparsers(title="commands")
    for module in COMMANDS:
        command = module.add_command(commands)
        command.set_defaults(handler=module.handle)
        command.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,  # after the command too
                             help="on an error, print the traceback as well")
    return parser


if __name__ == "__main__":
    sys.exit(main())

"""The dispatcher of ``resusfoam``: parse, run the chosen command, map errors to one line and an exit code.

Every sub-command (and any new one in the table of :mod:`resusfoam.cli`) gets these rules without code of its
own:

* **Numbers** (:mod:`resusfoam.commands.args`): nan/inf refused with the option's name, ``1e6`` integers.
* **Input files** (:mod:`resusfoam.input_files`), **sizes** (:mod:`resusfoam.limits`), **outputs**
  (:mod:`resusfoam.outputs`: checked up front, written atomically).
* **Exit codes** (:func:`dispatch`): 0 success, 2 bad input (:class:`InputError`, unreadable input files),
  1 failed run (:class:`~resusfoam.errors.RunFailure`, out of memory, an unexpected error), 128 + signal number
  when interrupted (130 Ctrl-C, 143 SIGTERM, 129 SIGHUP). A one-line message, never a traceback unless
  ``resusfoam --debug`` (or ``RESUSFOAM_DEBUG=1``).
* **Names.** Library code raises :class:`~resusfoam.errors.InputError` with the API name of the parameter;
  :func:`dispatch` maps it to the options of the command that ran (:func:`~resusfoam.commands.args.cli_flags`),
  so the command line says ``--u-tau-max``. Command modules may also raise with the option itself.
* **Signals** (:mod:`resusfoam.signals`): SIGTERM and SIGHUP raise :class:`~resusfoam.signals.Interrupted`.
"""
from __future__ import annotations

import argparse
import os
import signal
import sys
from typing import Sequence

from ..errors import InputError, RunFailure
from ..signals import install_signal_handlers
from .args import cli_flags, harden_parser

__all__ = ["EXIT_FAILED", "EXIT_INPUT", "dispatch"]

EXIT_FAILED = 1
EXIT_INPUT = 2


def dispatch(parser: argparse.ArgumentParser, argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` and run the chosen sub-command with the exit-code contract of the module docstring.

    Usage errors of argparse still raise SystemExit(2) after printing the usage and a line naming the option.
    """
    harden_parser(parser)
    if not any(a.dest == "debug" for a in parser._actions):
        parser.add_argument("--debug", action="store_true",
                            help="show Python tracebacks (also RESUSFOAM_DEBUG=1)")
    args = parser.parse_args(argv)
    debug = bool(getattr(args, "debug", False)) or os.environ.get("RESUSFOAM_DEBUG", "") not in ("", "0")
    # the command's full name in messages: "resusfoam dem vibrate", not "resusfoam dem"
    words = [getattr(args, k, None) for k in ("command", "dem_command")]
    name = " ".join(["resusfoam", *(w for w in words if isinstance(w, str) and w)])

    def fail(code: int, msg: str) -> int:
        print(f"{name}: error: {msg}", file=sys.stderr, flush=True)
        return code

    old = install_signal_handlers()
    try:
        return int(args.func(args) or 0)
    except InputError as exc:
        if debug:
            raise
        # the library names its API parameters (u_tau_max); the user typed options (--u-tau-max)
        return fail(EXIT_INPUT, str(exc.for_cli(cli_flags(parser, args))))
    except (FileNotFoundError, IsADirectoryError, NotADirectoryError, PermissionError) as exc:
        if debug:
            raise
        where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
        return fail(EXIT_INPUT, f"{where}{exc.strerror or exc}")
    except UnicodeDecodeError as exc:
        if debug:
            raise
        return fail(EXIT_INPUT, f"an input file is not UTF-8 text ({exc.reason} at offset {exc.start})")
    except RunFailure as exc:
        if debug:
            raise
        return fail(EXIT_FAILED, str(exc))
    except KeyboardInterrupt as exc:
        if debug:
            raise
        signum = getattr(exc, "signum", signal.SIGINT)
        print(f"{name}: interrupted ({signal.Signals(signum).name})", file=sys.stderr, flush=True)
        return 128 + signum
    except MemoryError:
        if debug:
            raise
        return fail(EXIT_FAILED, "out of memory (use smaller sizes, e.g. fewer --particles or --output-points)")
    except Exception as exc:  # noqa: BLE001 - no traceback for users; --debug shows it
        if debug:
            raise
        return fail(EXIT_FAILED, f"unexpected {type(exc).__name__}: {exc} (rerun with --debug for the traceback)")
    finally:
        for s, h in old.items():
            signal.signal(s, h)

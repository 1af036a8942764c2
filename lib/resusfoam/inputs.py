"""One input layer for every ``resusfoam`` sub-command: numbers, files, sizes, outputs, exit codes, signals.

Every sub-command (and any new one registered in :mod:`resusfoam.cli`) gets these rules without code of its own:

* **Numbers.** :func:`harden_parser` replaces ``type=float`` by :func:`finite_float` (nan and inf refused with
  the option's name) and ``type=int`` by :func:`integer` (also accepts ``1e6``-style integral values) in every
  sub-parser. API code checks with :func:`finite`.
* **Input files.** :func:`read_text` reads UTF-8 (a BOM is allowed); a directory, a missing file, binary or
  undecodable content is a one-line :class:`~resusfoam.errors.InputError` naming the option and the file.
  :func:`read_numeric_csv` parses a headed numeric CSV and names the option, the row (the file's line number,
  header = row 1) and the column of a bad cell; nan/inf are refused in the columns that must be finite.
* **Sizes.** :func:`check_size` compares the memory an option would make the command allocate with
  :func:`memory_limit` (half of ``MemAvailable`` of /proc/meminfo, or ``RESUSFOAM_MEMORY_LIMIT`` such as
  ``2GB``) before anything is allocated; the message gives the estimate and the limit.
  :data:`MAX_OUTPUT_POINTS` caps the rows of an output curve.
* **Outputs.** :func:`check_output` checks an output path before any work: its extension (``--plot k.xyz`` is
  refused up front), that it is not a directory, that its directory can be created and written. An existing
  output file is *replaced* (atomically); :func:`atomic_write` writes to a temporary file in the same directory
  and renames it over the target, so no partial output is ever left, and an OS error names the option and the
  final path, never the temporary file.
* **Exit codes** (:func:`run_command`): 0 success, 2 bad input (:class:`InputError`, unreadable input files),
  1 failed run (:class:`~resusfoam.errors.RunFailure`, out of memory, an unexpected error), 128 + signal number
  when interrupted (130 Ctrl-C, 143 SIGTERM, 129 SIGHUP). A one-line message, never a traceback unless
  ``resusfoam --debug`` (or ``RESUSFOAM_DEBUG=1``).
* **Names.** Library code raises :class:`~resusfoam.errors.InputError` with the API name of the parameter
  (``u_tau_max``; other parameters in the message between backticks, `` `u_tau_start` ``). :func:`run_command`
  maps them to the options of the command that ran (:func:`cli_flags`: argparse dest -> longest option string,
  positional -> metavar, plus the command's :func:`flag_aliases` where an API name differs from the dest), so
  the command line says ``--u-tau-max``. CLI modules may also raise with the option itself.
* **Signals.** SIGTERM and SIGHUP raise :class:`Interrupted` (a KeyboardInterrupt) in the main thread, so the
  code that owns child processes (``resusfoam run``/``study``, :mod:`resusfoam.foam.run`) stops their process
  groups, records the state and exits through the same path as Ctrl-C.
"""
from __future__ import annotations

import argparse
import csv
import io
import math
import os
import signal
import sys
import tempfile
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from .errors import InputError, RunFailure

__all__ = [
    "EXIT_FAILED", "EXIT_INPUT", "Interrupted", "MAX_OUTPUT_POINTS", "atomic_write", "check_output",
    "check_size", "cli_flags", "csv_output", "finite", "finite_float", "flag_aliases", "foam_value", "harden_parser",
    "input_file", "integer", "memory_limit", "plot_output", "read_numeric_csv", "read_text", "run_command",
]

EXIT_FAILED = 1
EXIT_INPUT = 2

#: extensions accepted for CSV tables and for plots (matplotlib picks the format from the extension)
CSV_SUFFIXES = (".csv", ".txt", ".dat")
PLOT_SUFFIXES = (".png", ".pdf", ".svg")
#: rows of an output curve: more than any plot can show; 1e6 rows are a ~100 MB CSV
MAX_OUTPUT_POINTS = 1_000_000


# ----------------------------------------------------------------------------------------------- numbers
def finite_float(text: str) -> float:
    """argparse type: a finite float (nan, inf refused)."""
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return v


def integer(text: str) -> int:
    """argparse type: an integer; ``1e6`` or ``1000000.0`` accepted when integral."""
    s = str(text).strip()
    try:
        return int(s)
    except ValueError:
        pass
    try:
        v = float(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if not math.isfinite(v) or v != int(v):
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}")
    return int(v)


def finite(option: str, value: Any) -> float:
    """``value`` as a finite float, else InputError naming ``option``."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(option, f"not a number: {value!r}") from None
    if not math.isfinite(v):
        raise InputError(option, f"must be a finite number, got {value!r}")
    return v


def harden_parser(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """Give every ``type=float``/``type=int`` argument of ``parser`` and its sub-parsers the checked types."""
    seen: set[int] = set()

    def walk(p: argparse.ArgumentParser) -> None:
        if id(p) in seen:
            return
        seen.add(id(p))
        for a in p._actions:
            if a.type is float:
                a.type = finite_float
            elif a.type is int:
                a.type = integer
            if isinstance(a, argparse._SubParsersAction):
                for sp in a.choices.values():
                    walk(sp)

    walk(parser)
    return parser


# ------------------------------------------------------------------------------------------------ memory
def _parse_bytes(text: str) -> int:
    s = text.strip().upper().replace(" ", "")
    mult = 1
    for suf, m in (("TB", 2**40), ("GB", 2**30), ("MB", 2**20), ("KB", 2**10), ("T", 2**40), ("G", 2**30),
                   ("M", 2**20), ("K", 2**10), ("B", 1)):
        if s.endswith(suf):
            s, mult = s[: -len(suf)], m
            break
    return int(float(s) * mult)


def memory_limit() -> tuple[int, str]:
    """(bytes, description) of the memory one command may plan to allocate."""
    env = os.environ.get("RESUSFOAM_MEMORY_LIMIT")
    if env:
        try:
            return _parse_bytes(env), "RESUSFOAM_MEMORY_LIMIT"
        except ValueError:
            raise InputError("RESUSFOAM_MEMORY_LIMIT", f"not a size such as 2GB: {env!r}") from None
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024 // 2, "half of the available memory"
    except OSError:
        pass
    return 4 * 2**30, "default limit"


def _fmt_bytes(n: float) -> str:
    for unit, m in (("TB", 2**40), ("GB", 2**30), ("MB", 2**20), ("kB", 2**10)):
        if n >= m:
            return f"{n / m:.3g} {unit}"
    return f"{n:.0f} B"


def check_size(option: str, count: int, bytes_each: float, what: str, *, factor: float = 1.0) -> None:
    """Refuse ``count`` items of ``bytes_each`` bytes (times ``factor``, e.g. other options) over the limit."""
    need = float(count) * float(bytes_each) * float(factor)
    limit, why = memory_limit()
    if need > limit:
        raise InputError(option, f"{count} {what} would need about {_fmt_bytes(need)} of memory, more than the "
                                 f"limit of {_fmt_bytes(limit)} ({why}; set RESUSFOAM_MEMORY_LIMIT to change it)")


def check_output_points(option: str, n: int, bytes_each: float = 200.0) -> None:
    """``--output-points``-style row counts: >= 2, <= MAX_OUTPUT_POINTS, and within the memory limit."""
    if n < 2:
        raise InputError(option, f"must be >= 2, got {n}")
    if n > MAX_OUTPUT_POINTS:
        raise InputError(option, f"{n} rows is over the limit of {MAX_OUTPUT_POINTS} output points")
    check_size(option, n, bytes_each, "output points")


# ------------------------------------------------------------------------------------------- input files
def input_file(option: str, path: str | os.PathLike[str]) -> Path:
    """``path`` checked to be an existing regular file (directory, missing: InputError naming ``option``)."""
    p = Path(path)
    if p.is_dir():
        raise InputError(option, f"{p} is a directory, expected a file")
    if not p.exists():
        parent = next((a for a in p.parents if a.exists()), None)
        if parent is not None and not parent.is_dir():
            raise InputError(option, f"{p}: no such file ({parent} is not a directory)")
        raise InputError(option, f"{p}: no such file")
    if not p.is_file():
        raise InputError(option, f"{p} is not a regular file")
    return p


def read_text(option: str, path: str | os.PathLike[str]) -> str:
    """The file as text: UTF-8, BOM allowed; binary or undecodable content is an InputError naming ``option``."""
    p = input_file(option, path)
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise InputError(option, f"cannot read {p}: {exc.strerror or exc}") from None
    if b"\0" in data:
        raise InputError(option, f"{p} is a binary file, expected UTF-8 text (NUL byte at offset {data.index(0)})")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(option, f"{p} is not UTF-8 text (undecodable byte 0x{data[exc.start]:02x} at offset "
                                 f"{exc.start})") from None


def read_numeric_csv(option: str, path: str | os.PathLike[str], required: Sequence[str],
                     columns: Iterable[str] | None = None, finite_columns: Iterable[str] | None = None,
                     ) -> dict[str, np.ndarray]:
    """A headed CSV as {column: float array}.

    ``required`` columns must be in the header; ``columns`` are parsed (default: all); ``finite_columns``
    (default: ``required``) must hold finite numbers. Blank lines and lines starting with ``#`` are skipped.
    Errors name ``option``, the file and the row (= line number in the file, header = row 1 when first).
    """
    p = Path(path)
    text = read_text(option, p)
    rows = [(n, r) for n, r in enumerate(csv.reader(io.StringIO(text)), start=1)
            if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#")]
    if not rows:
        raise InputError(option, f"{p}: empty file (expected a header with columns {','.join(required)})")
    header = [h.strip() for h in rows[0][1]]
    missing = [c for c in required if c not in header]
    if missing:
        raise InputError(option, f"{p}: missing column(s) {', '.join(missing)} (header is {','.join(header)!r})")
    want = list(header) if columns is None else list(dict.fromkeys([*required, *columns]))
    fin = set(required if finite_columns is None else finite_columns)
    idx = {c: header.index(c) for c in want if c in header}
    out: dict[str, list[float]] = {c: [] for c in idx}
    for n, row in rows[1:]:
        if len(row) < len(header) and max(idx.values()) >= len(row):
            raise InputError(option, f"{p}, row {n}: cannot read {len(row)} value(s), the header names "
                                     f"{len(header)} columns")
        for c, i in idx.items():
            cell = row[i].strip()
            try:
                v = float(cell)
            except ValueError:
                raise InputError(option, f"{p}, row {n}: cannot read column {c}: {cell!r} is not a number") from None
            if c in fin and not math.isfinite(v):
                raise InputError(option, f"{p}, row {n}: column {c} must be a finite number, got {cell!r}")
            out[c].append(v)
    return {c: np.asarray(v, dtype=np.float64) for c, v in out.items()}


def foam_value(option: str, value: str) -> str:
    """A raw OpenFOAM value for a dictionary entry: not empty, no ';', balanced brackets and quotes."""
    v = value.strip()
    if not v:
        raise InputError(option, "empty value (an entry needs a value, e.g. seed=1)")
    if v.count('"') % 2:
        raise InputError(option, f"unbalanced '\"' in value {value!r}")
    depth: list[str] = []
    pairs = {"(": ")", "[": "]", "{": "}"}
    in_str = False
    for ch in v:
        if ch == '"':
            in_str = not in_str
        elif in_str:
            continue
        elif ch == ";":
            raise InputError(option, f"';' in value {value!r} would end the entry early")
        elif ch in pairs:
            depth.append(pairs[ch])
        elif ch in ")]}":
            if not depth or depth.pop() != ch:
                raise InputError(option, f"unbalanced {ch!r} in value {value!r}")
    if depth:
        raise InputError(option, f"unclosed bracket in value {value!r} (missing {depth[-1]!r})")
    return v


# ------------------------------------------------------------------------------------------------ outputs
def check_output(option: str, path: str | os.PathLike[str] | None, suffixes: Sequence[str] | None = None, *,
                 directory: bool = False) -> Path | None:
    """Check an output path before any work (None passes through). See the module docstring."""
    if path is None:
        return None
    p = Path(path)
    if str(path) == "":
        raise InputError(option, "empty path")
    if directory:
        if p.exists() and not p.is_dir():
            raise InputError(option, f"{p} exists and is not a directory (an output directory is expected)")
    else:
        if p.is_dir():
            raise InputError(option, f"{p} is a directory, expected a file name")
        if suffixes is not None and p.suffix.lower() not in suffixes:
            got = f"extension {p.suffix!r}" if p.suffix else "no extension"
            raise InputError(option, f"{p}: {got}, expected {', '.join(suffixes)}")
    anc = p if directory and p.exists() else p.parent
    while not anc.exists():
        anc = anc.parent
    if not anc.is_dir():
        raise InputError(option, f"cannot write {p}: {anc} is not a directory")
    if not os.access(anc, os.W_OK | os.X_OK):
        raise InputError(option, f"cannot write {p}: directory {anc} is not writable")
    return p


def csv_output(option: str, path: str | os.PathLike[str] | None) -> Path | None:
    return check_output(option, path, CSV_SUFFIXES)


def plot_output(option: str, path: str | os.PathLike[str] | None) -> Path | None:
    return check_output(option, path, PLOT_SUFFIXES)


def atomic_write(option: str, path: str | os.PathLike[str], write: Callable[[Path], Any]) -> Path:
    """``write(tmp)`` to a temporary file next to ``path`` (same extension), then rename it onto ``path``.

    The temporary file is removed on any failure (or interruption); an OS error is an InputError naming
    ``option`` and ``path``.
    """
    p = Path(path)
    tmp: Path | None = None
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(prefix=f".{p.stem}.", suffix=".tmp" + p.suffix, dir=p.parent)
        os.close(fd)
        tmp = Path(name)
        write(tmp)
        os.replace(tmp, p)
        tmp = None
    except OSError as exc:
        raise InputError(option, f"cannot write {p}: {exc.strerror or exc}") from None
    finally:
        if tmp is not None:
            try:
                tmp.unlink()
            except OSError:
                pass
    return p


# ------------------------------------------------------------------------------------- signals, exit codes
class Interrupted(KeyboardInterrupt):
    """SIGTERM/SIGHUP (or SIGINT) received; ``signum`` gives the exit code 128 + signum."""

    def __init__(self, signum: int = signal.SIGINT) -> None:
        self.signum = int(signum)
        super().__init__(signal.Signals(signum).name)


def _raise_interrupted(signum: int, frame: Any) -> None:  # noqa: ARG001
    # further signals during the clean-up would abandon the children: ignore them from now on (the clean-up
    # is bounded: TERM, a few seconds, KILL)
    for s in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
        signal.signal(s, signal.SIG_IGN)
    raise Interrupted(signum)


def install_signal_handlers() -> dict[int, Any]:
    """SIGINT, SIGTERM, SIGHUP -> :class:`Interrupted` in the main thread; returns the previous handlers."""
    old: dict[int, Any] = {}
    if threading_main():
        for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            old[s] = signal.signal(s, _raise_interrupted)
    return old


def threading_main() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


# ------------------------------------------------------------------------------- API names -> CLI options
#: attribute of a parser holding its explicit API name -> option aliases (:func:`flag_aliases`)
_ALIASES_ATTR = "_resusfoam_flag_aliases"


def flag_aliases(parser: argparse.ArgumentParser, aliases: dict[str, str]) -> argparse.ArgumentParser:
    """Declare API names of ``parser``'s command that differ from its argparse dests, e.g. ``{"times": "--time"}``
    (an API parameter ``times`` behind the option ``--time``). :func:`cli_flags` adds them to the dest mapping.

    Every alias must name an option string or a positional's metavar of ``parser`` (a typo fails here, at
    registration, not when an error is shown)."""
    known = {o for a in parser._actions for o in a.option_strings}
    known |= {_positional_name(a) for a in parser._actions if not a.option_strings}
    bad = {k: v for k, v in aliases.items() if v not in known}
    if bad:
        raise ValueError(f"{parser.prog}: aliases to unknown options {bad}")
    setattr(parser, _ALIASES_ATTR, {**getattr(parser, _ALIASES_ATTR, {}), **aliases})
    return parser


def _positional_name(action: argparse.Action) -> str:
    mv = action.metavar
    if isinstance(mv, str) and mv:
        return mv
    return str(action.dest).upper()


def _parser_flags(parser: argparse.ArgumentParser) -> dict[str, str]:
    """dest -> the longest option string (positionals: their metavar, else the dest upper-cased), then aliases."""
    out: dict[str, str] = {}
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction) or a.dest in (None, argparse.SUPPRESS):
            continue
        out[a.dest] = max(a.option_strings, key=len) if a.option_strings else _positional_name(a)
    out.update(getattr(parser, _ALIASES_ATTR, {}))
    return out


def cli_flags(parser: argparse.ArgumentParser, args: argparse.Namespace | None = None) -> dict[str, str]:
    """API name -> command-line option for the command ``args`` chose: the main parser's options, then those of
    each sub-command parser on the way (following the dests of the sub-parser actions, so nested sub-commands
    work too), the innermost winning. Without ``args``: the main parser only."""
    flags = _parser_flags(parser)
    p: argparse.ArgumentParser | None = parser
    while p is not None and args is not None:
        sub = next((a for a in p._actions if isinstance(a, argparse._SubParsersAction)), None)
        if sub is None or sub.dest in (None, argparse.SUPPRESS):
            break
        chosen = getattr(args, sub.dest, None)
        p = sub.choices.get(chosen) if chosen is not None else None
        if p is not None:
            flags.update(_parser_flags(p))
    return flags


def run_command(parser: argparse.ArgumentParser, argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` and run the chosen sub-command with the exit-code contract of the module docstring.

    Usage errors of argparse still raise SystemExit(2) after printing the usage and a line naming the option.
    """
    harden_parser(parser)
    if not any(a.dest == "debug" for a in parser._actions):
        parser.add_argument("--debug", action="store_true",
                            help="show Python tracebacks (also RESUSFOAM_DEBUG=1)")
    args = parser.parse_args(argv)
    debug = bool(getattr(args, "debug", False)) or os.environ.get("RESUSFOAM_DEBUG", "") not in ("", "0")
    name = f"resusfoam {getattr(args, 'command', '') or ''}".strip()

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

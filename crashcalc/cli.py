"""Command line: ``python -m crashcalc solve CASE.json``, ``seek``, ``reconstruct``, ``montecarlo``, ``sweep``,
``report CASE.json -o case.pdf`` and ``schema``.

Results go to stdout as JSON (UTF-8; ``sweep --format csv`` as CSV, ``report -o -`` as PDF). Exit status
and stderr:

* 0: success; stderr stays empty (numpy's RuntimeWarnings and every other
  Python warning are kept off it), but for a Monte Carlo run's own warnings
  (:class:`crashcalc.montecarlo.RunWarning`: every sample refused, fewer
  than half valid), one line each after the result;
* 2: a bad input (the case file, standard input, an option): one line on
  stderr naming the field, the option or the file, and the valid range;
  every number option is bounded by its argparse ``type`` (:func:`whole`,
  :func:`finite`) before anything is computed;
* 1: the result could not be written (a full disk, a closed pipe, a ``-o``
  or ``--samples`` file that cannot be: :class:`~crashcalc.validation.OutputError`)
  or an internal error: one line on stderr;
* 130: interrupted.

Never a traceback. A command is a function of the parsed arguments that
returns the JSON-ready result (:data:`COMMANDS`); :func:`main` gives every
command the same reading, warning, output and error handling.
"""

from __future__ import annotations

import argparse
import datetime
import io
import json
import math
import os
import re
import sys
import warnings
from decimal import Decimal, InvalidOperation
from pathlib import Path
from typing import Callable

import numpy as np

from . import case as cs
from . import frames
from .case.blocks import MAX_SAMPLES, MAX_SEED, MAX_STARTS
from .seek import seek
from .sweep import MAX_POINTS
from .validation import InputError, OutputError

EPILOG = """examples:
  python -m crashcalc solve examples/colm_example1.json
  python -m crashcalc seek examples/colm_example1.json --vary vehicles.0.drag_factor --target restitution=0
  python -m crashcalc reconstruct examples/pim_example2_reconstruct.json
  python -m crashcalc montecarlo examples/colm_example1_continued_montecarlo.json --n 100000 --seed 1
  python -m crashcalc sweep examples/pim_example2.json --vary restitution --range 0 1 --steps 11 --output delta_v.0
  python -m crashcalc report examples/pim_example2.json -o example2.pdf

exit status: 0 success, 2 bad input (one line on stderr), 1 output not written or internal error
"""

#: Largest JSON indentation accepted [spaces]: a bigger one only makes the output huge.
MAX_INDENT = 16
#: Longest --vary or --target accepted [characters]: a case or result path is a few dozen.
MAX_PATH_CHARS = 200
#: Longest line written to stderr [characters]; a longer message (a huge unknown key quoted) is cut.
MAX_MESSAGE_CHARS = 2000


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # argparse takes "-1e400", "-inf" and "-1e3" for options (it knows only "-1" and "-1.5" as numbers), so
        # that "--range -1e3 5" failed with "expected 2 arguments": every number literal is a value here (no
        # option of this parser looks like a number)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message):   # one line, status 2
        raise _UsageError(message)

    def _get_values(self, action, arg_strings):
        # "--indent=--": argparse (3.11) drops the value "--" and hands the option an empty list, which no
        # type checked ("--indent" then failed inside json.dumps); the value is read, and refused, as given
        if action.option_strings and action.nargs is None and arg_strings == ["--"]:
            return self._get_value(action, "--")
        return super()._get_values(action, arg_strings)

    def print_help(self, file=None):   # argparse itself would drop a failed write silently
        out = file or sys.stdout
        if out is None:
            raise _OutputError("cannot write to standard output: closed")
        out.write(self.format_help())


#: A negative number literal as an option's value (``-1e3``, ``-.5``, ``-inf``, ``-1_000``), not an option.
NEGATIVE_NUMBER = re.compile(r"^-(?:(?:\d[\d_]*(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?|inf|infinity|nan)$", re.IGNORECASE)


class _UsageError(Exception):
    pass


class _OutputError(Exception):
    """The result could not be written to standard output (exit status 1)."""


def _indent(text: str) -> int:
    """``--indent``: an integer from 0 to :data:`MAX_INDENT` (an integer literal: "2", not "2.0")."""
    d = _whole_value(text)
    if d is None or d.as_tuple().exponent != 0 or not 0 <= d <= MAX_INDENT:
        raise argparse.ArgumentTypeError(f"must be an integer from 0 to {MAX_INDENT}; got {cs.short(text)}")
    return int(d)


#: Longest text of a number option read [characters]: "10000000" or "1e7" is short; a longer one is refused
#: before Python converts it (int() of 4,300 digits and more is refused by Python itself, with a message
#: naming no option).
MAX_NUMBER_CHARS = 40


def _given(text: str) -> str:
    """An option's text as a message quotes it: JSON, a long one cut with its length.

    >>> _given("2.5"), _given("1" + "0" * 400)
    ('"2.5"', '"1000000000000000000000000000000000000000…" (401 characters)')
    """
    if len(text) <= MAX_NUMBER_CHARS:
        return json.dumps(text, ensure_ascii=False)
    return json.dumps(text[:MAX_NUMBER_CHARS], ensure_ascii=False)[:-1] + f'…" ({len(text):,} characters)'


def _whole_value(text: str) -> Decimal | None:
    """``text`` as an exact decimal number ("12", "+3", "1_000", "1e5", "100000.0"), or None: not ASCII, too
    long (:data:`MAX_NUMBER_CHARS`), not a number, not finite. Exact, so that "9223372036854775807.0" is
    that integer and "1.0000000000000000001" no whole number (a float would round both)."""
    t = text.strip()
    if not t or len(t) > MAX_NUMBER_CHARS or not t.isascii():      # int() would read other scripts' digits
        return None
    try:
        d = Decimal(t)
    except (InvalidOperation, ValueError):
        return None
    return d if d.is_finite() else None


def whole(low: int, high: int, high_text: str = ""):
    """The argparse ``type`` of an integer option from ``low`` to ``high``: an integer literal, or a number
    literal of a whole value ("1e5", "100000.0"), read exactly; anything else (a fraction, inf, nan, a
    400-digit literal, a value out of range) is refused with one line naming the option and the range,
    before the value is used.

    >>> whole(1, 10)("1e1"), whole(0, 2 ** 63 - 1)("9223372036854775807.0")
    (10, 9223372036854775807)
    """
    span = f"a whole number from {low:,} to {high_text or f'{high:,}'}"

    def parse(text: str) -> int:
        d = _whole_value(text)
        if d is None or d != d.to_integral_value() or not low <= d <= high:   # compared before int(): 1e999999
            raise argparse.ArgumentTypeError(f"must be {span}; got {_given(text)}")
        return int(d)

    parse.__name__ = "whole number"       # what argparse calls the type in its own messages
    return parse


def finite(text: str) -> float:
    """The argparse ``type`` of a number option (a range's end, a sweep's value): a finite number, read
    before it is used (inf, nan and 1e400 are refused with one line naming the option).

    >>> finite("2.5"), finite("-1e3")
    (2.5, -1000.0)
    """
    t = text.strip()
    try:
        f = float(t) if len(t) <= MAX_NUMBER_CHARS and t.isascii() else math.nan
    except ValueError:
        f = math.nan
    if not math.isfinite(f):
        raise argparse.ArgumentTypeError(f"must be a finite number; got {_given(text)}")
    return f


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m crashcalc", description="Two-vehicle collision reconstruction (COLM and PIM).",
                epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    s = sub.add_parser("solve", help="solve a case file and print the result as JSON")
    s.add_argument("case", help="case JSON file ('-' for standard input)")
    s.add_argument("--axes", choices=("project", "sae"), default="project",
                   help="axes of the case file and the result: project (y left, counter-clockwise angles; default) "
                        "or sae (SAE J670: y right, clockwise angles and yaw rates)")
    k = sub.add_parser("seek", help="solve one input so that a result reaches a target value")
    k.add_argument("case", help="case JSON file ('-' for standard input)")
    k.add_argument("--vary", required=True, metavar="PATH", help="input to solve, e.g. vehicles.0.drag_factor")
    k.add_argument("--target", required=True, metavar="NAME=VALUE", help="result and its target, e.g. restitution=0")
    k.add_argument("--range", nargs=2, type=finite, metavar=("LO", "HI"), help="search range for the input")
    c = sub.add_parser("schema", help="print the JSON Schema of case files (docs/case.schema.json)")
    r = sub.add_parser("report", help="make the case report (inputs, results, warnings, diagrams, method) as a PDF")
    r.add_argument("case", help="case JSON file of method colm, pim or compare ('-' for standard input)")
    r.add_argument("-o", "--output", required=True, metavar="FILE", help="PDF file to write ('-' for standard output)")
    r.add_argument("--paper", choices=("a4", "letter"), default="a4", help="paper size (default a4)")
    r.add_argument("--date", type=_date, metavar="YYYY-MM-DD", help="the report's date (default today)")
    for q in (s, k, c, *_add_analysis_commands(sub)):
        add_indent(q)
    return p


def _add_analysis_commands(sub) -> list:
    """The reconstruct, montecarlo and sweep subcommands (crashcalc.reconstruct, .montecarlo, .sweep)."""
    r = sub.add_parser("reconstruct", help="solve the case's reconstruct block by weighted least squares")
    r.add_argument("case", help="case JSON file with a reconstruct block ('-' for standard input)")
    r.add_argument("--starts", type=whole(0, MAX_STARTS), metavar="K",
                   help=f"spread starts besides the case's values, 0 to {MAX_STARTS} (default: the block's, 4)")
    m = sub.add_parser("montecarlo", help="Monte Carlo of the case's uncertainty block")
    m.add_argument("case", help="case JSON file with an uncertainty block ('-' for standard input)")
    m.add_argument("--n", type=whole(1, MAX_SAMPLES), metavar="N",
                   help=f"samples, 1 to {MAX_SAMPLES:,} (default: the block's)")
    m.add_argument("--seed", type=whole(0, MAX_SEED, "2^63 - 1"), metavar="S",
                   help="seed, 0 to 2^63 - 1 (default: the block's)")
    m.add_argument("--output", action="append", metavar="PATH", help="result path to report (repeatable)")
    m.add_argument("--samples", metavar="FILE", help="write every sample to FILE (.csv or .parquet)")
    w = sub.add_parser("sweep", help="one input over a range (two: a grid), chosen outputs, as a table")
    w.add_argument("case", help="case JSON file ('-' for standard input)")
    w.add_argument("--vary", action="append", required=True, metavar="PATH",
                   help="input to vary (once, or twice for a grid)")
    w.add_argument("--range", action="append", nargs=2, type=finite, metavar=("LO", "HI"),
                   help="range of each --vary, in order")
    w.add_argument("--values", action="append", nargs="+", type=finite, metavar="V",
                   help="explicit values of a --vary instead of a range")
    w.add_argument("--steps", action="append", type=whole(1, MAX_POINTS), metavar="K",
                   help=f"points of each range, 1 to {MAX_POINTS:,} (one for all)")
    w.add_argument("--link", action="store_true", help="move every --vary together along one axis")
    w.add_argument("--output", action="append", metavar="PATH", help="result path to tabulate (repeatable)")
    w.add_argument("--format", choices=("json", "csv"), default="json", help="json (default) or csv")
    return [r, m, w]


def _date(text: str) -> datetime.date:
    try:
        return datetime.date.fromisoformat(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a date as YYYY-MM-DD; got {text!r}") from None


def add_indent(parser: argparse.ArgumentParser) -> None:
    """The ``--indent`` option every command that prints a result takes."""
    parser.add_argument("--indent", type=_indent, default=2, metavar="N",
                        help=f"JSON indentation, 0 to {MAX_INDENT} (default 2)")


# ------------------------------------------------------------------ reading --

def read_case(path: str) -> dict:
    """A parsed case from a file, or from standard input for ``-`` (at most 1 MiB + 1 byte read)."""
    if path != "-":
        return cs.load(path)
    stdin = sys.stdin
    if stdin is None or getattr(stdin, "closed", False):
        raise ValueError("standard input (-): closed, no case to read")
    source = getattr(stdin, "buffer", stdin)
    try:
        data = source.read(cs.MAX_CASE_BYTES + 1)
    except OSError as exc:
        raise ValueError(f"standard input (-): cannot be read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"standard input (-): not UTF-8 text (byte {exc.start})") from None
    return cs.parse(data or b"")


def _target(text: str) -> tuple[str, float]:
    name, sep, val = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise ValueError(f"--target: must be NAME=VALUE, e.g. restitution=0; got {cs.short(text)}")
    try:
        return name, float(val)
    except ValueError:
        raise ValueError(f"--target {name}: the value must be a number; got {cs.short(val)}") from None


def _path_option(option: str, text: str) -> str:
    if len(text) > MAX_PATH_CHARS:
        raise ValueError(f"--{option}: a path of at most {MAX_PATH_CHARS} characters; got {len(text):,}")
    return text


# ------------------------------------------------------------------ commands --

def _solve(args) -> dict:
    case = read_case(args.case)
    if args.axes == "sae":
        return frames.report_to_sae(cs.solve(frames.case_from_sae(case)))
    return cs.solve(case)


def _seek(args) -> dict:
    vary = _path_option("vary", args.vary)
    name, value = _target(_path_option("target", args.target))
    cs.field_for(vary)                      # the input path, before the case is read
    case = read_case(args.case)
    bracket = tuple(args.range) if args.range else None
    return seek(case, vary, name, value, bracket).to_dict()


def _schema(args) -> dict:
    return cs.case_schema()


def _reconstruct(args) -> dict:
    from .reconstruct import reconstruct
    return cs.plain(reconstruct(read_case(args.case), args.starts).to_dict())


def _montecarlo(args):
    from .montecarlo import run
    mc = run(read_case(args.case), args.output, n=args.n, seed=args.seed, samples=args.samples)
    return Warned(cs.plain(mc.to_dict()), tuple(w.message for w in mc.warnings))


def _sweep_command(args):
    table = _sweep(args, read_case(args.case))
    return Raw(table.to_csv().encode("utf-8")) if args.format == "csv" else cs.plain(table.to_dict())


def _sweep(args, case):
    from .sweep import axis, sweep
    paths, ranges, values = args.vary, list(args.range or []), list(args.values or [])
    if len(paths) > 2 and not args.link:
        raise ValueError(f"--vary: give one or two (two make a grid; --link moves more together); got {len(paths)}")
    if len(ranges) + len(values) != len(paths) or (values and ranges):
        raise ValueError("--range: give one --range LO HI (or one --values V ...) per --vary, all of one kind; "
                         f"got {len(paths)} --vary, {len(ranges)} --range, {len(values)} --values")
    steps = list(args.steps or [])
    if ranges and not steps:
        raise ValueError("--steps: required with --range (points of each range)")
    if len(steps) not in (0, 1, len(paths)):
        raise ValueError(f"--steps: give one for all or one per --vary; got {len(steps)}")
    axes = []
    for k, p in enumerate(paths):
        st = steps[k] if len(steps) == len(paths) else (steps[0] if steps else None)
        axes.append(axis(p, *ranges[k], st) if ranges else axis(p, values=values[k]))
    if args.link:
        first = axes[0]
        link = {a.paths[0]: a.values[0] for a in axes[1:]}
        axes = [axis(first.paths[0], values=first.values[0], link=link)]
    return sweep(case, axes, args.output)


def _report(args):
    """The PDF of a case (the workbench's typesetting, imported only here): written to ``-o``, or to
    standard output for ``-o -``."""
    try:
        import typst  # noqa: F401 -- the typesetter report_pdf runs
        from workbench.report import report_pdf
    except ImportError as exc:
        raise ValueError(f"report: needs the workbench (workbench/, typst and matplotlib): {exc}") from None
    pdf = report_pdf(read_case(args.case), date=args.date, paper=args.paper)
    if args.output == "-":
        return Raw(pdf)
    write_file(args.output, pdf, f"-o {args.output}: cannot write the PDF")
    return None


def write_file(path: str, data: bytes, what: str) -> None:
    """``data`` into the file ``path``, whole or not at all: a regular file (or a new one) is written beside
    itself under a temporary name and renamed over ``path``, so that a full disk never leaves half a PDF
    behind; a directory, a device, a pipe (/dev/full, /dev/stdout) or a symbolic link is opened as it is, and
    says why it cannot be written. :class:`OutputError` (exit status 1) with ``what`` and the reason if it cannot be."""
    target = Path(path)
    try:
        try:            # a symbolic link is written through, as open() would: not replaced by a file
            regular = not target.is_symlink() and (not target.exists() or target.is_file())
        except OSError:
            regular = False
        if regular:
            try:
                _replace(target, data)
                return
            except PermissionError:        # a directory we may not add to, a file we may still overwrite
                pass
        with open(target, "wb") as out:
            out.write(data)
    except OSError as exc:
        raise OutputError(f"{what}: {exc.strerror or exc}") from None


def _replace(target: Path, data: bytes) -> None:
    tmp = target.with_name(f".{target.name}.{os.getpid()}.part")
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)       # the umask applies, as for open()
        with os.fdopen(fd, "wb") as out:
            out.write(data)
            out.flush()
            os.fsync(out.fileno())
        os.replace(tmp, target)
    except BaseException:
        try:
            tmp.unlink()
        except OSError:
            pass
        raise


class Raw(bytes):
    """A command's output written as it is (CSV text, a PDF), not as JSON."""


class Warned:
    """A command's output (``body``, written as any other) with warnings: one line each on standard error
    ("crashcalc: warning: ..."), after the output is written; the exit status stays 0."""

    def __init__(self, body, warnings: tuple[str, ...]):
        self.body, self.warnings = body, warnings


#: Every command: its name -> a function of the parsed arguments returning the JSON-ready result (or
#: :class:`Raw` bytes written as they are, or None when the command wrote its own file).
#: A command registered here (and given its parser in :func:`build_parser`) gets the same
#: reading, warning, output and error handling as ``solve`` and ``seek``.
COMMANDS: dict[str, Callable[[argparse.Namespace], object]] = {
    "solve": _solve, "seek": _seek, "reconstruct": _reconstruct, "montecarlo": _montecarlo,
    "sweep": _sweep_command, "report": _report, "schema": _schema}


# ------------------------------------------------------------------ running --

def main(argv=None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        try:
            return _run(argv)
        except _OutputError as exc:
            _quiet_stdout()
            return _fail(str(exc), 1)
        except OutputError as exc:        # a file named by an option (-o, --samples) could not be written
            return _fail(str(exc), 1)
        except _UsageError as exc:
            return _fail(str(exc), 2)
        except InputError as exc:
            return _fail(exc.for_cli(), 2)
        except ValueError as exc:
            return _fail(str(exc), 2)
        except KeyboardInterrupt:
            return 130
        except Exception as exc:     # a bug: still one line, never a traceback
            return _fail(f"internal error ({type(exc).__name__}: {exc}); please report it with the case", 1)


def _run(argv) -> int:
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:       # --help: printed (flushed here, to see a failed write); argparse's status
        _flush_stdout()
        return exc.code if isinstance(exc.code, int) else 0
    except OSError as exc:          # --help into a full disk or a closed pipe
        raise _OutputError(f"cannot write to standard output: {exc.strerror or exc}") from None
    if args.command is None:
        raise _UsageError("choose a command: " + ", ".join(c for c in COMMANDS) + " (see --help)")
    out = COMMANDS[args.command](args)
    warned = out.warnings if isinstance(out, Warned) else ()
    out = out.body if isinstance(out, Warned) else out
    if out is not None:
        _write(out, getattr(args, "indent", 2))
    for text in warned:
        _say("warning", text)
    return 0


def _write(out, indent: int) -> None:
    """``out`` as JSON (or :class:`Raw` bytes as they are) on standard output, flushed; :class:`_OutputError`
    if it cannot be written."""
    if isinstance(out, Raw):
        data, text = bytes(out), None
    else:
        try:
            text = json.dumps(out, indent=indent, allow_nan=False, ensure_ascii=False) + "\n"
        except (TypeError, ValueError) as exc:
            raise RuntimeError(f"the result is not JSON: {exc}") from None
        data = text.encode("utf-8", "backslashreplace")
    stdout = sys.stdout
    try:
        if stdout is None:
            raise OSError("closed")
        buffer = getattr(stdout, "buffer", None)
        if buffer is not None:
            stdout.flush()
            buffer.write(data)
            buffer.flush()
        else:
            stdout.write(text if text is not None else data.decode("utf-8", "replace"))
            stdout.flush()
    except (OSError, ValueError) as exc:   # BrokenPipeError, ENOSPC (/dev/full), EIO; ValueError: closed file
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise _OutputError(f"cannot write the result to standard output: {why}") from None


def _flush_stdout() -> None:
    try:
        if sys.stdout is not None:
            sys.stdout.flush()
    except (OSError, ValueError) as exc:
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise _OutputError(f"cannot write to standard output: {why}") from None


def _quiet_stdout() -> None:
    """After a failed write: point stdout at /dev/null, so that Python's own flush at exit stays silent."""
    stdout = sys.stdout
    try:
        fd = stdout.fileno()
    except (AttributeError, OSError, ValueError, io.UnsupportedOperation):
        fd = None
    if fd is not None:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, fd)
        os.close(null)
    for stream in (stdout, getattr(stdout, "buffer", None)):
        try:
            stream.flush()
        except Exception:            # the unwritten bytes go to /dev/null, or nowhere
            pass


def _fail(message: str, status: int) -> int:
    _say("error", message)
    return status


def _say(kind: str, message: str) -> None:
    """One line on stderr, "crashcalc: error: ..." or "crashcalc: warning: ...", cut at
    :data:`MAX_MESSAGE_CHARS`."""
    line = " ".join(str(message).split())
    if len(line) > MAX_MESSAGE_CHARS:
        line = line[:MAX_MESSAGE_CHARS - 1] + "…"
    try:
        print(f"crashcalc: {kind}: {line}", file=sys.stderr, flush=True)
    except Exception:                # no stderr to write to: the status says it
        pass

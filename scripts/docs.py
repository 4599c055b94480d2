"""Generate the reference parts of docs/ (and README.md's figures) from the code, so they cannot drift.

    .venv/bin/python scripts/docs.py            # name every generated block and whether its file holds it
    .venv/bin/python scripts/docs.py --write    # refresh every generated block, and docs/case.schema.json

A generated block sits between ``<!-- name:start -->`` and ``<!-- name:end -->``
in hand-written prose; :func:`fill` replaces what is between the markers with
what the code says now. The blocks:

* ``docs/validation.md``: the article's printed values against the computed ones
  (``tests/article.py``, computed with :func:`crashcalc.case.solve` on ``examples/``)
  and the article's misprints;
* ``docs/case-format.md``: the example files (their ``notes``), the fields of
  every case record reachable from :class:`crashcalc.case.Case` (the
  declarations read by :func:`crashcalc.case.schema.fields_of`), the result
  fields of each worksheet (:func:`crashcalc.results.schema`) and the checks
  (:data:`crashcalc.checks.CHECKS`);
* ``docs/conventions.md``: the unit labels of :mod:`crashcalc.units`;
* ``docs/cli.md``: ``python -m crashcalc --help`` and each subcommand's help;
* ``README.md``: the headline figures (article values reproduced, core speed
  from ``benchmarks/results/core.json``).

``docs/case.schema.json`` is generated whole (:func:`crashcalc.case.case_schema`,
what ``python -m crashcalc schema`` prints). ``tests/test_docs.py`` checks that
every file holds exactly what this script generates.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import os
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from crashcalc import case as cs  # noqa: E402
from crashcalc import checks, cli, results, units  # noqa: E402
from crashcalc.case.schema import METHODS, fields_of  # noqa: E402
from crashcalc.validation import describe_range  # noqa: E402
from tests import article  # noqa: E402
from tests.helpers import matches_printed, printed_decimals  # noqa: E402

# ------------------------------------------------------------------ article vs computed --

SOURCES = [
    ("Example 1 (text)", "colm_example1", article.COLM_EXAMPLE1),
    ("Fig. 3 (COLM sheet)", "colm_example1_continued", {**article.FIG3, **article.FIG3_SCI}),
    ("Example 1 continued (text)", "colm_example1_continued", article.COLM_CONTINUED_TEXT),
    ("Fig. 8 (PIM Example 1)", "pim_example1", article.FIG8),
    ("Fig. 10 (PIM Example 2)", "pim_example2", article.FIG10),
    ("Table 1, point mass", "colm_example1_continued", article.TABLE1["colm"]),
    ("Table 1, planar Example 1", "pim_example1", article.TABLE1["pim1"]),
    ("Table 1, planar Example 2", "pim_example2", article.TABLE1["pim2"]),
]


def fmt(value: float, text: str) -> str:
    """``value`` written the way the article writes ``text`` (decimals, thousands separators, E notation)."""
    body = text.replace(",", "")
    if "E" in body.upper():
        return f"{value:.2E}"
    d = printed_decimals(text)
    out = f"{value:,.{d}f}" if "," in text else f"{value:.{d}f}"
    return "0." + "0" * d if out.strip("-0.,") == "" and d else out.replace("-0.00", "0.00")


def rows():
    """(source, result path, article text, computed text, same) for every printed value of the table."""
    for title, example, table in SOURCES:
        rep = cs.solve(cs.load(ROOT / "examples" / f"{example}.json"))
        for path, text in table.items():
            v = float(cs.get_path(rep, path))
            yield title, path, text, fmt(v, text), "yes" if matches_printed(v, text) else "**no**"


def article_table() -> str:
    lines = ["| source | quantity (result path) | article | computed | same at printed precision |",
             "|---|---|---:|---:|:---:|"]
    lines += [f"| {a} | `{b}` | {c} | {d} | {e} |" for a, b, c, d, e in rows()]
    return "\n".join(lines) + "\n"


def misprints() -> str:
    lines = ["| where | article prints | follows from its inputs | why |", "|---|---:|---:|---|"]
    lines += [f"| {k} | {v['printed']} | {v['computed']} | {cell(v['why'])} |" for k, v in article.MISPRINTS.items()]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ case fields --

def cell(text) -> str:
    """Text for a markdown table cell: no line breaks, no bare ``|`` (``|mu_0|`` must not end a cell), and a
    docstring's reStructuredText (double back-quotes, roles such as :func:) as markdown code."""
    text = re.sub(r":\w+:`", "`", " ".join(str(text).split())).replace("``", "`")
    return text.replace("|", r"\|")


def records(root: type = cs.Case) -> list[tuple[type, str]]:
    """Every record type reachable from ``root`` through record fields, with the case path it sits at
    (``vehicles.<i>.travel.<j>``), in breadth-first order."""
    out: list[tuple[type, str]] = []
    todo = [(root, "")]
    while todo:
        record, path = todo.pop(0)
        if any(r is record for r, _ in out):
            continue
        out.append((record, path))
        depth = path.count("<")
        for name, f in fields_of(record).items():
            if f.kind == "record":
                todo.append((f.record, f"{path}.{name}".lstrip(".")))
            elif f.kind == "records":
                todo.append((f.record, f"{path}.{name}.<{'ijk'[depth]}>".lstrip(".")))
    return out


def unit_text(kind: str) -> str:
    """A unit kind's label in US / SI (once when both are the same; empty for a pure number)."""
    us, si = kind_label(kind, "US"), kind_label(kind, "SI")
    return us if us == si else f"{us} / {si}"


def kind_label(kind: str, system: str) -> str:
    """:func:`crashcalc.units.label`, with the composite kinds some results have."""
    if kind == "length^2":
        return units.label("length", system) + "²"
    if kind == "mass^2":
        return f"({units.label('mass', system)})²"
    if kind == "momentum":
        return units.label("impulse", system)
    if kind == "bool":
        return ""
    return units.label(kind, system)


def _default_text(value) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, (int, float)):
        return f"{value:,g}"
    return f'"{value}"' if isinstance(value, str) else str(value)


def _count_text(f) -> str:
    lo, hi = f.min_items, f.max_items
    if lo == hi:
        return f"exactly {lo}"
    if hi is None:
        return "any number of" if lo == 0 else f"at least {lo}"
    return f"at most {hi}" if lo == 0 else f"{lo} to {hi}"


def valid_text(f) -> str:
    """What values a field takes, in words: for a number its range as ``Field.range_text`` words it, without the
    unit (the table gives it a column of its own, US and SI), then required or the default."""
    if f.kind == "text":
        out = "text"
    elif f.kind == "bool":
        out = "true or false"
    elif f.kind == "choice":
        out = f.choices_text or ", ".join(f"`{c}`" for c in f.choices)
    elif f.kind == "record":
        out = f"an object (`{f.record.__name__}`, below)"
    elif f.kind == "records":
        out = f"a list of {_count_text(f)} objects (`{f.record.__name__}`, below)"
    else:
        each = f.whole_text() if f.whole else describe_range(**f.limits())
        if f.lengths:
            n = [str(k) for k in f.lengths]
            out = f"{', '.join(n[:-1])} or {n[-1]} numbers, each {each}" if len(n) > 1 else f"{n[0]} numbers, each {each}"
        elif f.vector:
            out = f"2 numbers, each {each}"
        else:
            out = each
    if f.required:
        out += "; required"
    if f.default is not None:
        out += f"; default {_default_text(f.default)}"
    return out


def method_text(methods: tuple[str, ...]) -> str:
    return "all" if tuple(methods) == METHODS else ", ".join(methods)


def field_table(record: type) -> str:
    """The fields of one case record: name, unit, valid values, methods (where they differ), meaning."""
    declared = fields_of(record)
    with_methods = any(tuple(f.methods) != METHODS for f in declared.values())
    head = ["field", "unit (US / SI)", "valid", *(["methods"] if with_methods else []), "meaning"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, f in declared.items():
        unit = unit_text(f.kind) if f.numeric else ""
        row = [f"`{name}`", unit, valid_text(f), *([method_text(f.methods)] if with_methods else []), f.doc]
        lines.append("| " + " | ".join(cell(c) for c in row) + " |")
    return "\n".join(lines) + "\n"


def record_block(record: type, path: str):
    def make() -> str:
        doc = (record.__doc__ or "").strip().split("\n")[0]
        where = f" (at `{path}`)" if path else " (the top level of a case file)"
        return f"`{record.__name__}`{where}: {doc}\n\n" + field_table(record)
    return make


def examples_table() -> str:
    lines = ["| file | method | name | source and notes |", "|---|---|---|---|"]
    for p in sorted((ROOT / "examples").glob("*.json")):
        raw = json.loads(p.read_text())
        lines.append(f"| `{p.name}` | {raw.get('method', '')} | {cell(raw.get('name', ''))} | "
                     f"{cell(raw.get('notes', ''))} |")
    return "\n".join(lines) + "\n"


def evidence_kinds() -> str:
    from crashcalc.case.blocks import EVIDENCE_KINDS, PER_VEHICLE_KINDS
    lines = ["| kind | compared with | needs `vehicle` |", "|---|---|:---:|"]
    lines += [f"| `{k}` | {cell(v)} | {'yes' if k in PER_VEHICLE_KINDS else 'no'} |" for k, v in EVIDENCE_KINDS.items()]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ results and checks --

SHAPES = {(): "scalar", ("vehicle",): "[vehicle]", ("component",): "[component]", ("bounds",): "[low, high]",
          ("vehicle", "component"): "[vehicle][component]"}


def result_fields(result_type: type, prefix: str = ""):
    """(dotted name, declaration, optional) of every numeric field of a result type, groups flattened."""
    for f in dataclasses.fields(result_type):
        if "quantity" in f.metadata:
            yield prefix + f.name, f.metadata["quantity"], f.default is None
        elif "group" in f.metadata:
            yield from result_fields(f.metadata["group"], prefix + f.name + ".")


def worksheet_of(result_type: type):
    """The worksheet function that returns ``result_type``."""
    from crashcalc import planar, pointmass
    return {results.COLMResult: pointmass.colm, results.PIMResult: planar.pim,
            results.PointMassImpactResult: pointmass.impact}[result_type]


def result_table(result_type: type) -> str:
    """The declared outputs of one worksheet's result: name, unit, shape and what it is. A field the worksheet
    always leaves empty (the energy split of the point-mass sheets) is left out (:func:`crashcalc.batch.output_names`);
    one it fills only for some inputs (crush energy with crush) is marked optional."""
    from crashcalc import batch
    declared = results.schema(result_type)
    always = set(batch.output_names(worksheet_of(result_type)))
    offered = set(batch.output_names(worksheet_of(result_type), optional=True))
    lines = ["| field | unit (US / SI) | shape | meaning |", "|---|---|---|---|"]
    for name, q, _ in result_fields(result_type):
        assert declared[name] is q
        if name not in offered:
            continue
        notes = q.doc + ("" if name in always else ("; " if q.doc else "") + "optional: only with its inputs")
        lines.append(f"| `{name}` | {cell(unit_text(q.kind))} | {SHAPES[q.axes]} | {cell(notes)} |")
    groups = [f for f in dataclasses.fields(result_type) if "group" in f.metadata]
    text = "\n".join(lines) + "\n"
    for f in groups:
        text += f"\n`{f.name}.*`: {cell(' '.join((f.metadata['group'].__doc__ or '').split()))}\n"
    return text


def result_block(result_type: type):
    def make() -> str:
        doc = " ".join((result_type.__doc__ or "").split())
        return f"`{result_type.__name__}` (method `{results.METHODS[result_type]}`): {cell(doc)}\n\n" \
               + result_table(result_type)
    return make


def checks_table() -> str:
    lines = ["| code | kind | methods | title | explanation |", "|---|---|---|---|---|"]
    lines += [f"| `{c.code}` | {c.kind} | {c.method_text} | {cell(c.title)} | {cell(c.explanation)} |"
              for c in checks.CHECKS.values()]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ units and command line --

def units_table() -> str:
    lines = ["| quantity | US | SI |", "|---|---|---|"]
    lines += [f"| {kind.replace('_', ' ')} | {units.LABELS['US'][kind] or '–'} | {units.LABELS['SI'][kind] or '–'} |"
              for kind in units.LABELS["US"]]
    return "\n".join(lines) + "\n"


#: argparse wraps its help at the terminal's width; the docs are written at this one.
HELP_COLUMNS = "100"


def help_text(*argv: str) -> str:
    """What ``python -m crashcalc [argv] --help`` prints, at :data:`HELP_COLUMNS` columns."""
    saved = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = HELP_COLUMNS
    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):
            cli.build_parser().parse_args([*argv, "--help"])
    finally:
        if saved is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = saved
    return out.getvalue()


def subcommands() -> list[str]:
    """The subcommands of ``python -m crashcalc``, in the parser's order."""
    import argparse
    parser = cli.build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return list(action.choices)


def help_block(*argv: str):
    return lambda: f"```text\n$ python -m crashcalc {' '.join((*argv, '--help'))}\n{help_text(*argv)}```\n"


# ------------------------------------------------------------------ README figures --

def figures() -> str:
    """The README's headline figures: article values reproduced, and the recorded core speed."""
    values = list(rows())
    same = sum(r[4] == "yes" for r in values)
    core = json.loads((ROOT / "benchmarks" / "results" / "core.json").read_text())["throughput"]

    def rate(worksheet: str) -> float:
        row = next(r for r in core[worksheet]["rows"] if r["path"] == "batch.evaluate"
                   and r["chunk"] == 16384)
        return row["best_rate"] / 1e6

    share = f"All {len(values)}" if same == len(values) else f"Only {same} of the {len(values)}"
    return (f"{share} values the article prints on Figs. 3, 8 and 10, in Table 1 and in its text are reproduced "
            f"at their printed precision, and its {len(article.MISPRINTS)} misprints are explained "
            f"([docs/validation.md](docs/validation.md)). One core evaluates "
            f"{rate('pim'):.1f} M planar (PIM) and {rate('colm'):.1f} M point-mass (COLM) cases per second "
            "([benchmarks/README.md](benchmarks/README.md)).\n")


# ------------------------------------------------------------------ the files --

def _case_format_blocks() -> dict:
    blocks = {"examples": examples_table, "evidence-kinds": evidence_kinds, "checks": checks_table}
    blocks.update({f"fields-{r.__name__}": record_block(r, p) for r, p in records()})
    blocks.update({f"results-{results.METHODS[t]}": result_block(t) for t in results.RESULT_TYPES})
    return blocks


def _cli_blocks() -> dict:
    return {"cli-help": help_block(), **{f"cli-help-{c}": help_block(c) for c in subcommands()}}


#: file (relative to the repository) -> its generated blocks: name -> function giving the block's text.
FILES = {
    "docs/validation.md": lambda: {"article-table": article_table, "misprints": misprints},
    "docs/case-format.md": _case_format_blocks,
    "docs/conventions.md": lambda: {"units": units_table},
    "docs/cli.md": _cli_blocks,
    "README.md": lambda: {"figures": figures},
}
SCHEMA = "docs/case.schema.json"


def schema_text() -> str:
    """docs/case.schema.json, as ``python -m crashcalc schema`` prints it."""
    return json.dumps(cs.case_schema(), indent=2, ensure_ascii=False) + "\n"


def fill(text: str, blocks: dict) -> str:
    """``text`` with every marked block replaced by its freshly generated text (``ValueError`` naming a
    block whose markers are missing)."""
    for name, make in blocks.items():
        start, end = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
        if text.count(start) != 1 or text.count(end) != 1:
            raise ValueError(f"{name}: needs one {start} and one {end}")
        head, rest = text.split(start, 1)
        _, tail = rest.split(end, 1)
        text = f"{head}{start}\n{make()}{end}{tail}"
    return text


def generated() -> dict[str, str]:
    """Every generated file's text as it should be (file name relative to the repository -> text)."""
    out = {name: fill((ROOT / name).read_text(), blocks()) for name, blocks in FILES.items()}
    out[SCHEMA] = schema_text()
    return out


def main(argv: list[str]) -> int:
    stale = [name for name, text in generated().items()
             if not (ROOT / name).exists() or (ROOT / name).read_text() != text]
    if "--write" in argv:
        for name, text in generated().items():
            (ROOT / name).write_text(text)
        print("written: " + ", ".join(stale) if stale else "every generated block was current")
        return 0
    for name in [*FILES, SCHEMA]:
        print(f"{name}: {'STALE (run with --write)' if name in stale else 'current'}")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

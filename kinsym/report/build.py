"""Build build/REPORT.md and build/REPORT.html from the sections' records.

Each paper section exposes a ``report`` module with ``comparisons()``,
``errata()`` and optionally ``figures()``, ``assumptions()`` and ``TITLE``.
This module only collects and formats those records; it computes nothing.
A section that is missing or fails is reported as such, never skipped silently.
"""

from __future__ import annotations

import datetime as _dt
import html
import importlib
import json
import os
import platform
import re
import subprocess
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

from kinsym.report.records import Comparison, Erratum

__all__ = [
    "SECTIONS",
    "Section",
    "ReportResult",
    "collect_sections",
    "needs_explanation",
    "is_unexplained",
    "admits_unexplained",
    "render_markdown",
    "markdown_to_html",
    "write_report",
]

# (paper section, module, paper's section title), in paper order.
SECTIONS: tuple[tuple[str, str, str], ...] = (
    ("2", "kinsym.fourbar.report",
     "Kinematic Synthesis of the Steering Four-Bar Linkage"),
    ("3", "kinsym.focal.report",
     "Replacement of the Four-Bar Linkage with Its Focal Six-Bar Equivalent"),
    ("4", "kinsym.spherical.report",
     "The Synthesis of a Spherical Four-Bar Linkage Coupling the Steering Wheel "
     "with the Steering Mechanism"),
    ("beyond", "kinsym.refine.report",
     "Beyond the paper: structural-error optima, convergence with n, minimax"),
    ("charts", "kinsym.charts.report",
     "Beyond the paper: design charts over rho and the steering range"),
)

# The acceptance threshold: differences above this must be explained.
REL_THRESHOLD = 5e-3
_PACKAGES = ("sympy", "numpy", "mpmath", "scipy", "matplotlib", "python-flint",
             "nbclient", "ipykernel", "markdown")


@dataclass
class Section:
    """One paper section's records, or why they are missing."""

    number: str
    module: str
    title: str
    status: str = "ok"  # "ok" | "missing" | "error"
    error: str = ""
    comparisons: list[Comparison] = field(default_factory=list)
    errata: list[Erratum] = field(default_factory=list)
    assumptions: list[str] = field(default_factory=list)
    figures: list[tuple[str, object]] = field(default_factory=list)
    # kinsym-only results (no paper value): rows of quantity, value, unit, note
    summary_table: list[dict] = field(default_factory=list)
    seconds: float = 0.0


@dataclass
class ReportResult:
    markdown: Path
    html: Path
    json: Path
    sections: list[Section]
    unexplained: list[Comparison]
    figures: list[Path]

    @property
    def counts(self) -> dict[str, int]:
        out = {"match": 0, "close": 0, "differs": 0}
        for s in self.sections:
            for c in s.comparisons:
                out[c.verdict] = out.get(c.verdict, 0) + 1
        return out


def _call(mod, name: str, default):
    f = getattr(mod, name, None)
    return default if f is None else list(f())


def collect_sections(specs: Sequence[tuple[str, str, str]] = SECTIONS) -> list[Section]:
    """Import each section's report module (guarded) and gather its records."""
    out = []
    for number, path, title in specs:
        sec = Section(number, path, title)
        t0 = time.perf_counter()
        try:
            mod = importlib.import_module(path)
        except ModuleNotFoundError as exc:
            if exc.name != path:  # the module exists but one of its imports fails
                sec.status, sec.error = "error", f"{type(exc).__name__}: {exc}"
            else:
                sec.status, sec.error = "missing", f"module {path} does not exist yet"
            out.append(sec)
            continue
        except Exception as exc:  # report the broken section, build the rest
            sec.status, sec.error = "error", f"import: {type(exc).__name__}: {exc}"
            out.append(sec)
            continue
        sec.title = getattr(mod, "TITLE", title)
        for attr, default in (("comparisons", None), ("errata", None),
                              ("assumptions", []), ("figures", []),
                              ("summary_table", [])):
            try:
                got = _call(mod, attr, default)
            except Exception as exc:
                sec.status = "error"
                sec.error += f"{attr}(): {type(exc).__name__}: {exc}; "
                continue
            if got is None:
                sec.status = "error"
                sec.error += f"{attr}() is not defined; "
                continue
            setattr(sec, attr, got)
        sec.error = sec.error.rstrip("; ")
        sec.seconds = time.perf_counter() - t0
        out.append(sec)
    return out


# ---------------------------------------------------------------- formatting


def _rel(c: Comparison) -> float | None:
    return None if c.paper == 0 else abs(c.difference) / abs(c.paper)


def needs_explanation(c: Comparison) -> bool:
    """A 'differs' verdict or a relative difference above 0.5 %; agreement to
    the paper's printed digits ('match') is explained by its rounding."""
    r = _rel(c)
    return c.verdict == "differs" or (
        c.verdict != "match" and r is not None and r > REL_THRESHOLD)


def admits_unexplained(c: Comparison) -> bool:
    """Needs an explanation and the note honestly says 'unexplained'."""
    return needs_explanation(c) and "unexplained" in c.note.lower()


def is_unexplained(c: Comparison) -> bool:
    """Needs an explanation and its note is empty (the issue's acceptance)."""
    return needs_explanation(c) and not c.note.strip()


def _num(x: float, decimals: int | None) -> str:
    if decimals is None:
        return f"{x:.8g}"
    if x != 0 and abs(x) < 10.0 ** (-decimals):
        return f"{x:.3e}"  # would print as 0.000...; show its magnitude instead
    return f"{x:.{decimals}f}"


def _more(c: Comparison) -> int | None:
    # kinsym is printed with at least two more decimals than the paper.
    return None if c.digits is None else c.digits + 2


def _cell(text: str) -> str:
    """Escape what would break a Markdown table cell or start emphasis."""
    text = " ".join(str(text).split())
    return (text.replace("\\", "\\\\").replace("|", "\\|").replace("*", "\\*")
            .replace("<", "&lt;").replace(">", "&gt;"))


def _anchor(eid: str) -> str:
    return "erratum-" + re.sub(r"[^a-z0-9]+", "-", eid.lower()).strip("-")


def _link_errata(text: str, ids: Sequence[str]) -> str:
    for eid in sorted(ids, key=len, reverse=True):
        text = re.sub(rf"(?<![\w-]){re.escape(eid)}(?![\w-])",
                      f"[{eid}](#{_anchor(eid)})", text)
    return text


def _difference(c: Comparison) -> str:
    d = _num(c.difference, _more(c))
    if d[0] not in "+-":
        d = "+" + d
    r = _rel(c)
    return d if r is None else f"{d} ({100 * c.difference / abs(c.paper):+.3f} %)"


def _note(c: Comparison, ids: Sequence[str]) -> str:
    if is_unexplained(c):
        return "**UNEXPLAINED**"
    return _link_errata(_cell(c.note), ids)


def _header(now: _dt.datetime) -> list[str]:
    import kinsym

    def ver(p: str) -> str:
        try:
            return metadata.version(p)
        except metadata.PackageNotFoundError:
            return "not installed"

    try:
        git = subprocess.run(["git", "describe", "--always", "--dirty"],
                             capture_output=True, text=True, timeout=10,
                             cwd=Path(kinsym.__file__).parent).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        git = ""
    pk = ", ".join(f"{p} {ver(p)}" for p in _PACKAGES)
    return [
        "# kinsym reproduction report",
        "",
        "Yao & Angeles, *The Kinematic Synthesis of Steering Mechanisms*: every "
        "number the paper prints, side by side with kinsym's derivation.",
        "",
        f"- kinsym {getattr(kinsym, '__version__', '?')}"
        + (f" (git {git})" if git else ""),
        f"- date: {now.isoformat(timespec='seconds')}",
        f"- machine: {platform.node()}, {platform.platform()}, "
        f"{platform.machine()}, {os.cpu_count()} CPUs",
        f"- Python {platform.python_version()}; {pk}",
        "",
        "Verdicts: **match** = kinsym rounds to the paper's printed digits; "
        "**close** = within 0.5 %; **differs** = otherwise. Paper values are shown "
        "with the digits the paper prints, kinsym's with at least two more. Every "
        "difference over 0.5 % must be explained by a note (an erratum, a stated "
        "assumption, or an honest 'unexplained'); rows without one are flagged "
        "**UNEXPLAINED**.",
        "",
    ]


def _summary(sections: Sequence[Section]) -> list[str]:
    L = ["## Summary", "",
         "| section | status | comparisons | match | close | differs "
         "| noted 'unexplained' | UNEXPLAINED (no note) | errata |",
         "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    tot = [0] * 7
    for s in sections:
        v = [c.verdict for c in s.comparisons]
        row = [len(v), v.count("match"), v.count("close"), v.count("differs"),
               sum(map(admits_unexplained, s.comparisons)),
               sum(map(is_unexplained, s.comparisons)), len(s.errata)]
        tot = [a + b for a, b in zip(tot, row, strict=True)]
        row_s = [str(x) for x in row]
        if row[5]:
            row_s[5] = f"**{row[5]}**"
        L.append(f"| [Sec. {s.number}](#sec-{s.number}) | {s.status} | "
                 + " | ".join(row_s) + " |")
    L.append("| **total** | | " + " | ".join(str(x) for x in tot) + " |")
    return L + [""]


def _notebooks(runs) -> list[str]:
    L = ["## Notebooks", ""]
    if runs is None:
        return L + ["Not executed in this run (`--report-only`).", ""]
    if not runs:
        return L + ["No `NN-*.ipynb` notebooks were found.", ""]
    L += ["| notebook | status | cells run | seconds | executed copy |",
          "|---|---|---:|---:|---|"]
    for r in runs:
        status = "ok" if r.ok else f"**FAILED**: {_cell(r.error)}"
        link = f"[{r.name}](notebooks/{r.name})" if r.written else "not written"
        L.append(f"| {r.name} | {status} | {r.cells_run}/{r.code_cells} | "
                 f"{r.seconds:.1f} | {link} |")
    return L + [""]


def _section(s: Section, ids: Sequence[str], figs: dict[str, str]) -> list[str]:
    title = re.sub(r"^Sec\.\s*[\d.]+\s*[:\u2014-]*\s*", "", s.title) or s.title
    L = [f'<a id="sec-{s.number}"></a>', "", f"## Sec. {s.number}: {title}", "",
         f"Source: `{s.module}`" + (f" ({s.seconds:.1f} s)" if s.seconds else ""), ""]
    if s.status == "missing":
        return L + [f"**Section missing**: {_cell(s.error)}.", ""]
    if s.error:
        L += [f"**Section error**: {_cell(s.error)}", ""]
    L += ["### Assumptions", ""]
    L += [f"- {_cell(a)}" for a in s.assumptions] or ["(none stated by the section)"]
    L += ["", "### Comparisons", ""]
    if s.comparisons:
        L += ["| quantity | reference | paper | kinsym | difference | verdict | note |",
              "|---|---|---:|---:|---:|---|---|"]
        for c in s.comparisons:
            q = _cell(c.quantity) + (f" ({_cell(c.unit)})" if c.unit else "")
            L.append(f"| {q} | {_cell(c.ref)} | {_num(c.paper, c.digits)} | "
                     f"{_num(c.kinsym, _more(c))} | {_difference(c)} | {c.verdict} | "
                     f"{_note(c, ids)} |")
    else:
        L.append("(no comparisons)")
    L.append("")
    if s.summary_table:
        L += ["### Results (kinsym only: the paper prints no value)", "",
              "| quantity | value | unit | note |", "|---|---:|---|---|"]
        for row in s.summary_table:
            v = row.get("value", "")
            v = f"{v:.6g}" if isinstance(v, float) else str(v)
            L.append(f"| {_cell(str(row.get('quantity', '')))} | {_cell(v)} | "
                     f"{_cell(str(row.get('unit', '')))} | "
                     f"{_cell(str(row.get('note', '')))} |")
        L.append("")
    if s.figures:
        L += ["### Figures", ""]
        for name, _ in s.figures:
            if name in figs:
                L += [f"![{name}]({figs[name]})", "", f"*{_cell(name)}*", ""]
            else:
                L += [f"- {_cell(name)}: not saved", ""]
    return L


def _sec(e: Erratum, s: Section) -> str:
    return e.section if re.fullmatch(r"\d+(\.\d+)*", e.section) else s.number


def _errata(sections: Sequence[Section], ids: Sequence[str]) -> list[str]:
    L = ["## Errata", ""]
    E = [(s, e) for s in sections for e in s.errata]
    if not E:
        return L + ["(none recorded)", ""]
    L += [f"{len(E)} places where the printed paper disagrees with kinsym's "
          "derivation; the derivation wins.", ""]
    for s, e in E:
        L += [f'<a id="{_anchor(e.id)}"></a>', "",
              f"### {_cell(e.id)}: {_cell(e.where)} (Sec. {_sec(e, s)})",
              "",
              f"- **printed**: {_cell(e.printed)}",
              f"- **derived**: {_cell(e.derived)}",
              f"- **evidence**: {_link_errata(_cell(e.evidence), ids)}",
              ""]
    return L


def _unexplained(sections: Sequence[Section], ids: Sequence[str]) -> list[str]:
    L = ["## Unexplained differences", "",
         "Every comparison with verdict 'differs' or a relative difference over "
         "0.5 %, with its explanation.", ""]
    rows = [(s, c) for s in sections for c in s.comparisons if needs_explanation(c)]
    if not rows:
        return L + ["None: every comparison agrees within 0.5 %.", ""]
    for s, c in rows:
        why = ("**UNEXPLAINED** (no note)" if is_unexplained(c)
               else _link_errata(_cell(c.note), ids))
        L.append(f"- Sec. {s.number}, {_cell(c.quantity)} ({_cell(c.ref)}): "
                 f"paper {_num(c.paper, c.digits)}, kinsym "
                 f"{_num(c.kinsym, _more(c))}, {c.verdict}: {why}")
    return L + [""]


def render_markdown(sections: Sequence[Section], *, runs=None,
                    figures: dict[str, str] | None = None,
                    now: _dt.datetime | None = None) -> str:
    """The whole report as Markdown (figures: name -> relative image path)."""
    now = now or _dt.datetime.now(_dt.UTC)
    ids = [e.id for s in sections for e in s.errata]
    L = _header(now) + _summary(sections) + _notebooks(runs)
    for s in sections:
        L += _section(s, ids, figures or {})
    L += _errata(sections, ids) + _unexplained(sections, ids)
    return "\n".join(L) + "\n"


# ---------------------------------------------------------------------- HTML

_CSS = """body{font-family:system-ui,sans-serif;max-width:72rem;margin:2rem auto;
padding:0 1rem;line-height:1.45;color:#222}
table{border-collapse:collapse;margin:1rem 0;font-size:.9rem}
th,td{border:1px solid #ccc;padding:.25rem .5rem;vertical-align:top}
th{background:#f3f3f3}td:nth-child(n+3){font-variant-numeric:tabular-nums}
img{max-width:100%;border:1px solid #eee}code{background:#f6f6f6;padding:0 .2rem}
strong{color:#a00}h2{border-bottom:1px solid #ddd;margin-top:2.5rem}"""


def _inline(text: str) -> str:
    """Minimal inline Markdown: escapes, code, bold, italics, images, links."""
    keep: list[str] = []

    def hold(s: str) -> str:
        keep.append(s)
        return f"\x00{len(keep) - 1}\x00"

    text = re.sub(r"\\([\\|*_<>`])", lambda m: hold(html.escape(m.group(1))), text)
    text = re.sub(r"&(lt|gt|amp);", lambda m: hold(m.group(0)), text)
    text = re.sub(r'<a id="[^"]*"></a>', lambda m: hold(m.group(0)), text)
    text = html.escape(text, quote=False)
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
    text = re.sub(r"!\[([^\]]*)\]\(([^)]+)\)", r'<img alt="\1" src="\2">', text)
    text = re.sub(r"\[([^\]]+)\]\(([^)]+)\)", r'<a href="\2">\1</a>', text)
    text = re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", text)
    text = re.sub(r"(?<!\w)\*(.+?)\*(?!\w)", r"<em>\1</em>", text)
    return re.sub(r"\x00(\d+)\x00", lambda m: keep[int(m.group(1))], text)


def _split_row(line: str) -> list[str]:
    cells = re.split(r"(?<!\\)\|", line.strip().strip("|"))
    return [c.strip() for c in cells]


def _fallback_html(md: str) -> str:
    """Headings, paragraphs, bullet lists and pipe tables: enough for REPORT.md."""
    out, lines, i = [], md.splitlines(), 0
    while i < len(lines):
        line = lines[i]
        if not line.strip():
            i += 1
        elif m := re.match(r"(#{1,6}) (.*)", line):
            n = len(m.group(1))
            out.append(f"<h{n}>{_inline(m.group(2))}</h{n}>")
            i += 1
        elif line.startswith("|"):
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                rows.append(_split_row(lines[i]))
                i += 1
            body = [r for r in rows[2:]]
            head = "".join(f"<th>{_inline(c)}</th>" for c in rows[0])
            trs = "".join("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r)
                          + "</tr>" for r in body)
            out.append(f"<table><thead><tr>{head}</tr></thead><tbody>{trs}</tbody>"
                       "</table>")
        elif line.startswith("- "):
            items = []
            while i < len(lines) and lines[i].startswith("- "):
                items.append(f"<li>{_inline(lines[i][2:])}</li>")
                i += 1
            out.append("<ul>" + "".join(items) + "</ul>")
        else:
            para = []
            while i < len(lines) and lines[i].strip() and not re.match(
                    r"(#{1,6} |\||- )", lines[i]):
                para.append(lines[i])
                i += 1
            out.append(f"<p>{_inline(' '.join(para))}</p>")
    return "\n".join(out)


def markdown_to_html(md: str, *, title: str = "kinsym reproduction report") -> str:
    """Standalone HTML page: the `markdown` package with 'tables', else a
    minimal converter (the report uses only headings, lists and tables)."""
    try:
        import markdown
    except ImportError:
        body = _fallback_html(md)
    else:
        body = markdown.markdown(md, extensions=["tables"], output_format="html")
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title><style>{_CSS}</style></head>"
            f"<body>\n{body}\n</body></html>\n")


# --------------------------------------------------------------------- write


@contextmanager
def figure_env(fig_dir: Path) -> Iterator[None]:
    """Set KINSYM_SAVE_FIGS=1 and KINSYM_FIG_DIR for the block (then restore),
    so kinsym.plotting.style.save writes into ``fig_dir``."""
    new = {"KINSYM_SAVE_FIGS": "1", "KINSYM_FIG_DIR": str(Path(fig_dir).resolve())}
    old = {k: os.environ.get(k) for k in new}
    os.environ.update(new)
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _save_figures(sections: Sequence[Section], fig_dir: Path) -> tuple[dict, list]:
    import matplotlib.pyplot as plt

    from kinsym.plotting.style import save

    links, paths = {}, []
    with figure_env(fig_dir):
        for s in sections:
            for name, fig in s.figures:
                try:
                    got = save(fig, name)
                except Exception as exc:  # one broken figure must not sink the report
                    s.error = (s.error + "; " if s.error else "") + (
                        f"figure {name}: {type(exc).__name__}: {exc}")
                    continue
                finally:
                    plt.close(fig)
                paths += got
                png = [p for p in got if p.suffix == ".png"]
                if png:
                    links[name] = f"figures/{png[0].name}"
    return links, paths


def write_report(out_dir: str | os.PathLike = "build",
                 sections: Sequence[Section] | None = None, *, runs=None,
                 progress=None) -> ReportResult:
    """Write ``out_dir``/REPORT.md, REPORT.html, comparisons.json and the
    sections' figures (``out_dir``/figures). ``runs``: notebook results."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if sections is None:
        if progress:
            progress("collecting report sections ...")
        sections = collect_sections()
    sections = list(sections)
    links, paths = _save_figures(sections, out / "figures")
    md = render_markdown(sections, runs=runs, figures=links)
    md_path, html_path, js_path = out / "REPORT.md", out / "REPORT.html", out / (
        "comparisons.json")
    md_path.write_text(md, encoding="utf-8")
    html_path.write_text(markdown_to_html(md), encoding="utf-8")
    js_path.write_text(json.dumps({
        "sections": [{"number": s.number, "module": s.module, "status": s.status,
                      "error": s.error,
                      "comparisons": [c.to_dict() for c in s.comparisons],
                      "errata": [e.to_dict() for e in s.errata]} for s in sections],
    }, indent=1), encoding="utf-8")
    unexplained = [c for s in sections for c in s.comparisons if is_unexplained(c)]
    return ReportResult(md_path, html_path, js_path, sections, unexplained, paths)

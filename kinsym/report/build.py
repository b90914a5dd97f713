"""Build build/REPORT.md and build/REPORT.html from the sections' records.

The sections are the modules of :mod:`kinsym.report.sections`, in paper
order. Each exposes ``TITLE``, ``comparisons()``, ``errata()``,
``assumptions()`` and ``figures()``. This module only collects and formats
their records; it computes nothing. A section whose records fail to build is
reported as such, never skipped silently. Markdown is rendered to HTML by the
``markdown`` package.
"""

from __future__ import annotations

import datetime as _dt
import html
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
from types import ModuleType

from kinsym.report.records import CLOSE_REL, Comparison, Erratum, Figure, half_unit
from kinsym.report.sections import charts, focal, fourbar, refine, spherical

__all__ = [
    "SECTIONS",
    "Section",
    "ReportResult",
    "collect_sections",
    "needs_explanation",
    "is_unexplained",
    "admits_unexplained",
    "number_notes",
    "render_markdown",
    "markdown_to_html",
    "write_report",
]

# (anchor key, heading label, module), in the paper's order.
SECTIONS: tuple[tuple[str, str, ModuleType], ...] = (
    ("2", "Sec. 2", fourbar),
    ("3", "Sec. 3", focal),
    ("4", "Sec. 4", spherical),
    ("ext-a", "Extension A (beyond the paper)", refine),
    ("ext-b", "Extension B (beyond the paper)", charts),
)

_PACKAGES = ("sympy", "numpy", "mpmath", "scipy", "matplotlib", "python-flint",
             "nbclient", "ipykernel", "markdown")


@dataclass
class Section:
    """One section's records, or why they could not be built."""

    number: str  # anchor key: "2", "3", "4", "ext-a", ...
    module: str
    title: str
    label: str = ""  # heading label, e.g. "Sec. 2"
    status: str = "ok"  # "ok" | "error"
    error: str = ""
    comparisons: list[Comparison] = field(default_factory=list)
    errata: list[Erratum] = field(default_factory=list)
    assumptions: list[str] = field(default_factory=list)
    figures: list[Figure] = field(default_factory=list)
    # kinsym-only results (no paper value): rows of quantity, value, unit, note
    summary_table: list[dict] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def heading(self) -> str:
        return f"{self.label or 'Sec. ' + self.number}: {self.title}"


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


def collect_sections(specs: Sequence[tuple[str, str, ModuleType]] = SECTIONS
                     ) -> list[Section]:
    """Gather every section's records; a failing call marks the section."""
    out = []
    for number, label, mod in specs:
        sec = Section(number, mod.__name__, mod.TITLE, label)
        t0 = time.perf_counter()
        for attr in ("comparisons", "errata", "assumptions", "figures",
                     "summary_table"):
            fn = getattr(mod, attr, None)
            if fn is None and attr == "summary_table":
                continue
            try:
                setattr(sec, attr, list(fn()))
            except Exception as exc:  # report the broken section, build the rest
                sec.status = "error"
                sec.error += f"{attr}(): {type(exc).__name__}: {exc}; "
        sec.error = sec.error.rstrip("; ")
        sec.seconds = time.perf_counter() - t0
        out.append(sec)
    return out


# ---------------------------------------------------------------- verdicts


def _rel(c: Comparison) -> float | None:
    return None if c.paper == 0 else abs(c.difference) / abs(c.paper)


def needs_explanation(c: Comparison) -> bool:
    """A 'differs' verdict or a relative difference above 0.5 %; agreement to
    the paper's printed digits ('match') is explained by its rounding."""
    r = _rel(c)
    return c.verdict == "differs" or (
        c.verdict != "match" and r is not None and r > CLOSE_REL)


def _explained_by(c: Comparison) -> str:
    return " ".join([c.note, *c.cites]).strip()


def admits_unexplained(c: Comparison) -> bool:
    """Needs an explanation and its note honestly says 'unexplained'."""
    return needs_explanation(c) and "unexplained" in _explained_by(c).lower()


def is_unexplained(c: Comparison) -> bool:
    """Needs an explanation and carries neither a note nor a cited note."""
    return needs_explanation(c) and not _explained_by(c)


def _num(x: float, decimals: int | None) -> str:
    if decimals is None:
        return f"{x:.8g}"
    if x != 0 and abs(x) < 10.0 ** (-decimals):
        return f"{x:.3e}"  # would print as 0.000...; show its magnitude instead
    return f"{x:.{decimals}f}"


def _more(c: Comparison) -> int | None:
    # kinsym is printed with at least two more decimals than the paper.
    return None if c.digits is None else c.digits + 2


def _rule(c: Comparison) -> str:
    """Why the verdict is what it is, in the terms of the rule."""
    h = half_unit(c.digits)
    tol = f"{h:g}" if h is not None else "1e-12"
    d = abs(c.difference)
    if c.verdict == "match":
        return f"|d| = {d:.2g} <= {tol}"
    r = _rel(c)
    rel = "" if r is None else f"{100 * r:.3g} %"
    if c.verdict == "close":
        return f"|d| > {tol}; {rel} <= {100 * CLOSE_REL:g} %"
    return f"|d| > {tol}; {rel} > {100 * CLOSE_REL:g} %" if rel else f"|d| > {tol}"


# ---------------------------------------------------------------- formatting


def _cell(text: str) -> str:
    """Escape what would break a Markdown table cell or start emphasis."""
    text = " ".join(str(text).split())
    return (text.replace("\\", "\\\\").replace("|", "\\|").replace("*", "\\*")
            .replace("<", "&lt;").replace(">", "&gt;"))


def _anchor(eid: str) -> str:
    return "erratum-" + re.sub(r"[^a-z0-9]+", "-", eid.lower()).strip("-")


def _link_errata(text: str, ids: Sequence[str]) -> str:
    for eid in sorted(ids, key=len, reverse=True):
        text = re.sub(rf"(?<![\w\-\[#]){re.escape(eid)}(?![\w-])",
                      f"[{eid}](#{_anchor(eid)})", text)
    return text


def _difference(c: Comparison) -> str:
    d = _num(c.difference, _more(c))
    if d[0] not in "+-":
        d = "+" + d
    r = _rel(c)
    return d if r is None else f"{d} ({100 * c.difference / abs(c.paper):+.3f} %)"


def _verdict(c: Comparison) -> str:
    return f'<span class="v-{c.verdict}">{c.verdict}</span>'


_SHORT = 60  # a row note this short is printed in its row


def number_notes(sections: Sequence[Section]) -> dict[str, int]:
    """Every note the report states at length, numbered once in report order:
    each section's assumptions, the notes its rows cite, and any row note
    longer than ``_SHORT`` characters (rows and the differences chapter then
    cite it by number instead of repeating it)."""
    seen: dict[str, int] = {}
    for s in sections:
        texts = [*s.assumptions, *(t for c in s.comparisons for t in c.cites),
                 *(c.note for c in s.comparisons if len(c.note) > _SHORT)]
        for t in texts:
            if t.strip() and t not in seen:
                seen[t] = len(seen) + 1
    return seen


def _notes_of(s: Section, notes: dict[str, int], first: dict[str, str]) -> list[str]:
    own = [t for t, k in notes.items() if first[t] == s.number]
    return sorted(own, key=notes.__getitem__)


def _note_link(k: int) -> str:
    return f"[N{k}](#note-{k})"


def _row_note(c: Comparison, notes: dict[str, int], ids: Sequence[str]) -> str:
    if is_unexplained(c):
        return "**UNEXPLAINED**"
    refs = [_note_link(notes[t]) for t in c.cites]
    inline = ""
    if c.note.strip():
        if c.note in notes:
            refs.append(_note_link(notes[c.note]))
        else:
            inline = _link_errata(_cell(c.note), ids)
    return "; ".join(p for p in (", ".join(refs), inline) if p)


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
    pct = f"{100 * CLOSE_REL:g} %"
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
        "## How to read the verdicts",
        "",
        "One rule decides every verdict; d = kinsym - paper.",
        "",
        f"- {_verdict_word('match')}: kinsym's value, rounded to the decimals the "
        "paper prints, is the printed value: |d| <= half a unit in the last printed "
        "place (0.005 for a value printed as 0.17).",
        f"- {_verdict_word('close')}: not a match, but |d| <= {pct} of the printed "
        "value.",
        f"- {_verdict_word('differs')}: otherwise.",
        "",
        "The width of a match therefore depends on how many digits the paper "
        "prints: 0.0037 matches anything within 0.00005 (1.4 % of it), 49.2807 only "
        "within 0.00005 (1e-6 of it). A -0.8 % row can be a match and a +0.5 % row "
        "differ; the *rule* column of every table shows the test that decided it. "
        "Paper values are shown with the digits the paper prints, kinsym's with "
        f"two more. Every row that differs or is off by more than {pct} carries an "
        "explanation: an erratum (E...), a numbered note (N...), or an honest "
        "'unexplained'; a row without one would be flagged **UNEXPLAINED**.",
        "",
    ]


def _verdict_word(v: str) -> str:
    return f'<span class="v-{v}">**{v}**</span>'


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
        L.append(f"| [{s.label or 'Sec. ' + s.number}](#sec-{s.number}) | "
                 f"{s.status} | " + " | ".join(row_s) + " |")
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


def _figure_lines(s: Section, figs: dict[str, str]) -> list[str]:
    L = ["### Figures", ""]
    for k, f in enumerate(s.figures, 1):
        what = (f"reproduces the paper's {f.paper_figure}" if f.paper_figure
                else "beyond the paper")
        tag = s.number if s.number[:1].isdigit() else s.number[-1:].upper()
        cap = f"Figure {tag}.{k} ({what}). {_cell(f.caption)}"
        if f.name in figs:
            L += [f"![{_cell(f.caption)}]({figs[f.name]})", "", f"*{cap}*", ""]
        else:
            L += [f"- {cap} (not saved)", ""]
    return L


def _section(s: Section, ids: Sequence[str], figs: dict[str, str],
             notes: dict[str, int], first: dict[str, str]) -> list[str]:
    L = [f'<a id="sec-{s.number}"></a>', "", f"## {_cell(s.heading)}", "",
         f"Source: `{s.module}`" + (f" ({s.seconds:.1f} s)" if s.seconds else ""), ""]
    if s.error:
        L += [f"**Section error**: {_cell(s.error)}", ""]
    L += ["### Assumptions and notes", ""]
    own = _notes_of(s, notes, first)
    for t in own:
        k = notes[t]
        text = _link_errata(_cell(t[:1].upper() + t[1:]), ids)
        L += [f'- <a id="note-{k}"></a>**N{k}.** {text}']
    if not own:
        L.append("(none stated by the section)")
    L += ["", "### Comparisons", ""]
    if s.comparisons:
        L += ["| quantity | reference | paper | kinsym | difference | verdict | rule "
              "| explanation |",
              "|---|---|---:|---:|---:|---|---|---|"]
        for c in s.comparisons:
            q = _cell(c.quantity) + (f" ({_cell(c.unit)})" if c.unit else "")
            L.append(f"| {q} | {_cell(c.ref)} | {_num(c.paper, c.digits)} | "
                     f"{_num(c.kinsym, _more(c))} | {_difference(c)} | "
                     f"{_verdict(c)} | {_cell(_rule(c))} | "
                     f"{_row_note(c, notes, ids)} |")
    else:
        L.append("(no comparisons: the paper prints no number here)")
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
        L += _figure_lines(s, figs)
    return L


def _errata(sections: Sequence[Section], ids: Sequence[str]) -> list[str]:
    L = ["## Errata", ""]
    E = [(s, e) for s in sections for e in s.errata]
    if not E:
        return L + ["(none recorded)", ""]
    L += [f"{len(E)} places where the printed paper disagrees with kinsym's "
          "derivation or with its own numbers; the derivation wins.", ""]
    for s, e in E:
        where = e.section if re.fullmatch(r"\d+(\.\d+)*", e.section) else s.number
        L += [f'<a id="{_anchor(e.id)}"></a>', "",
              f"### {_cell(e.id)}: {_cell(e.where)} (Sec. {where})",
              "",
              f"- **printed**: {_cell(e.printed)}",
              f"- **derived**: {_cell(e.derived)}",
              f"- **evidence**: {_link_errata(_cell(e.evidence), ids)}",
              ""]
    return L


def _differences(sections: Sequence[Section], ids: Sequence[str],
                 notes: dict[str, int]) -> list[str]:
    pct = f"{100 * CLOSE_REL:g} %"
    L = ["## Differences and their explanations", "",
         f"Every comparison that differs or is off by more than {pct}, with the "
         "erratum or note that explains it.", ""]
    rows = [(s, c) for s in sections for c in s.comparisons if needs_explanation(c)]
    if not rows:
        return L + [f"None: every comparison agrees within {pct}.", ""]
    n_un = sum(is_unexplained(c) for _, c in rows)
    n_hon = sum(admits_unexplained(c) for _, c in rows)
    L += [f"{len(rows)} rows; {len(rows) - n_un - n_hon} explained, {n_hon} noted "
          f"as unexplained, {n_un} without a note.", ""]
    for s, c in rows:
        why = _row_note(c, notes, ids)
        L.append(f"- {s.label or 'Sec. ' + s.number}, {_cell(c.quantity)} "
                 f"({_cell(c.ref)}): paper {_num(c.paper, c.digits)}, kinsym "
                 f"{_num(c.kinsym, _more(c))}, {_verdict(c)}: {why}")
    return L + [""]


def render_markdown(sections: Sequence[Section], *, runs=None,
                    figures: dict[str, str] | None = None,
                    now: _dt.datetime | None = None) -> str:
    """The whole report as Markdown (figures: name -> relative image path)."""
    now = now or _dt.datetime.now(_dt.UTC)
    ids = [e.id for s in sections for e in s.errata]
    notes = number_notes(sections)
    first: dict[str, str] = {}
    for s in sections:
        for t in [*s.assumptions, *(t for c in s.comparisons for t in c.cites),
                  *(c.note for c in s.comparisons)]:
            first.setdefault(t, s.number)
    L = _header(now) + _summary(sections) + _notebooks(runs)
    for s in sections:
        L += _section(s, ids, figures or {}, notes, first)
    L += _errata(sections, ids) + _differences(sections, ids, notes)
    return "\n".join(L) + "\n"


# ---------------------------------------------------------------------- HTML

_CSS = """body{font-family:system-ui,sans-serif;max-width:76rem;margin:2rem auto;
padding:0 1rem;line-height:1.45;color:#222}
table{border-collapse:collapse;margin:1rem 0;font-size:.88rem}
th,td{border:1px solid #ccc;padding:.25rem .5rem;vertical-align:top}
th{background:#f3f3f3}td:nth-child(n+3){font-variant-numeric:tabular-nums}
img{max-width:100%;border:1px solid #eee}code{background:#f6f6f6;padding:0 .2rem}
h2{border-bottom:1px solid #ddd;margin-top:2.5rem}
.v-match{color:#0a6b2d;font-weight:600}.v-close{color:#9a6700;font-weight:600}
.v-differs{color:#b3261e;font-weight:600}"""


def markdown_to_html(md: str, *, title: str = "kinsym reproduction report") -> str:
    """Standalone HTML page rendered by the ``markdown`` package (tables)."""
    from kinsym.errors import require_extra

    require_extra("the HTML report", "notebooks", "markdown")  # one line, exit 2
    import markdown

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
            for f in s.figures:
                try:
                    got = save(f.figure, f.name)
                except Exception as exc:  # one broken figure must not sink the report
                    s.error = (s.error + "; " if s.error else "") + (
                        f"figure {f.name}: {type(exc).__name__}: {exc}")
                    continue
                finally:
                    plt.close(f.figure)
                paths += got
                png = [p for p in got if p.suffix == ".png"]
                if png:
                    links[f.name] = f"figures/{png[0].name}"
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
    notes = number_notes(sections)
    js_path.write_text(json.dumps({
        "notes": {f"N{k}": t for t, k in notes.items()},
        "sections": [{"number": s.number, "module": s.module, "title": s.title,
                      "status": s.status, "error": s.error,
                      "comparisons": [{**c.to_dict(), "rule": _rule(c),
                                       "cites": [f"N{notes[t]}" for t in c.cites]}
                                      for c in s.comparisons],
                      "errata": [e.to_dict() for e in s.errata]} for s in sections],
    }, indent=1), encoding="utf-8")
    unexplained = [c for s in sections for c in s.comparisons if is_unexplained(c)]
    return ReportResult(md_path, html_path, js_path, sections, unexplained, paths)

"""The index of `coaxrotor reproduce`: its entries (:class:`Item`), the report that collects them
(:class:`Report`) and the index page written from it (index.md and index.html)."""

from __future__ import annotations

import html
from dataclasses import dataclass, field
from pathlib import Path

from ..io.writers import atomic_write_text, provenance_lines


@dataclass
class Item:
    """One entry of the index: a figure (png + csv) or a table (csv + markdown text).

    Parameters
    ----------
    key : str
        The paper's figure or table it reproduces ("Fig. 8", "Table 1") or the study's name.
    title : str
        Heading in the index.
    caption : str
        What the entry shows and how it was computed.
    png : str or None, optional
        The figure's file name, relative to the output folder.
    csv : str or None, optional
        The data file's name, relative to the output folder.
    markdown : str or None, optional
        A Markdown table shown in the index.
    """

    key: str
    title: str
    caption: str
    png: str | None = None
    csv: str | None = None
    markdown: str | None = None


@dataclass
class Report:
    """What a reproduction wrote: the output folder, its index entries in order and the summary notes.

    Parameters
    ----------
    out : pathlib.Path
        The output folder.
    items : list of Item, optional
        The index entries, in order.
    notes : list of str, optional
        The summary lines (RMS errors, warnings, studies without input data).
    """

    out: Path
    items: list[Item] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def add(self, item: Item):
        """Append ``item`` (an :class:`Item`) to the index entries."""
        self.items.append(item)


def markdown_table(header, rows, fmt="{:.4f}") -> str:
    """A Markdown table of ``rows`` under ``header``; floats formatted with ``fmt``.

    Parameters
    ----------
    header : sequence of str
        Column names.
    rows : iterable of sequence
        The rows (floats formatted, anything else by ``str``).
    fmt : str, optional
        Format of the floats.

    Returns
    -------
    str
        The table's Markdown text.
    """

    def cell(v):
        return fmt.format(v) if isinstance(v, float) else str(v)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def write_index(rep: Report):
    """Write the report's index page, index.md and index.html, listing every item and note.

    Parameters
    ----------
    rep : Report
        The report; the pages are written into ``rep.out``.
    """
    md = ["# coaxrotor: reproduction of Leishman & Ananthan (2006)", "",
          *(ln.lstrip("# ") for ln in provenance_lines()), "", "## Summary", ""]
    md += [f"- {n}" for n in rep.notes]
    html_parts = ["<!doctype html><html><head><meta charset='utf-8'><title>coaxrotor reproduce</title>",
                  "<style>body{font-family:sans-serif;max-width:980px;margin:auto}img{max-width:100%}"
                  "table{border-collapse:collapse}td,th{border:1px solid #aaa;padding:2px 6px;font-size:12px}</style>",
                  "</head><body><h1>coaxrotor: reproduction of Leishman &amp; Ananthan (2006)</h1><ul>"]
    html_parts += [f"<li>{html.escape(n)}</li>" for n in rep.notes]
    html_parts.append("</ul>")
    for it in rep.items:
        md += ["", f"## {it.title}", "", it.caption, ""]
        html_parts.append(f"<h2>{html.escape(it.title)}</h2><p>{html.escape(it.caption)}</p>")
        if it.png:
            md.append(f"![{it.title}]({it.png})")
            html_parts.append(f"<img src='{it.png}' alt='{html.escape(it.title)}'>")
        if it.markdown:
            md += ["", it.markdown]
            html_parts.append(_md_table_to_html(it.markdown))
        if it.csv:
            md.append(f"\nData: [{it.csv}]({it.csv})")
            html_parts.append(f"<p>Data: <a href='{it.csv}'>{it.csv}</a></p>")
    html_parts.append("</body></html>")
    atomic_write_text(rep.out / "index.md", "\n".join(md) + "\n")
    atomic_write_text(rep.out / "index.html", "\n".join(html_parts) + "\n")


def _md_table_to_html(md):
    lines = [ln for ln in md.splitlines() if ln.startswith("|") and not ln.startswith("|---")]
    out = ["<table>"]
    for i, ln in enumerate(lines):
        cells = [c.strip() for c in ln.strip("|").split("|")]
        tag = "th" if i == 0 else "td"
        out.append("<tr>" + "".join(f"<{tag}>{html.escape(c)}</{tag}>" for c in cells) + "</tr>")
    out.append("</table>")
    return "".join(out)


def relative_name(out: Path, p) -> str | None:
    """``p`` relative to the output folder ``out`` (as given where it lies elsewhere; None stays None).

    Parameters
    ----------
    out : pathlib.Path
        The output folder.
    p : str or path-like or None
        A file written by a study.

    Returns
    -------
    str or None
        The relative name.
    """
    if p is None:
        return None
    p = Path(p)
    try:
        return str(p.relative_to(out))
    except ValueError:
        return str(p)

"""A report as a list of blocks (headings, paragraphs, tables, figures), written once and
rendered twice: Markdown with figures linked beside it, and one self-contained HTML file with
the figures embedded."""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Sequence, Union


@dataclass(frozen=True)
class Heading:
    level: int
    text: str


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Table:
    header: Sequence[str]
    rows: Sequence[Sequence[str]]


@dataclass(frozen=True)
class Figure:
    path: Path  # a PNG file
    caption: str


Block = Union[Heading, Paragraph, Table, Figure]


@dataclass
class Document:
    title: str
    blocks: List[Block] = field(default_factory=list)

    def heading(self, level: int, text: str) -> None:
        self.blocks.append(Heading(level, text))

    def paragraph(self, text: str) -> None:
        self.blocks.append(Paragraph(text))

    def table(self, header: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
        self.blocks.append(Table(list(header), [list(row) for row in rows]))

    def figure(self, path: Path, caption: str) -> None:
        self.blocks.append(Figure(Path(path), caption))

    # -- rendering ----------------------------------------------------------------------------
    def markdown(self, relative_to: Path) -> str:
        """Markdown; figures are linked relative to the directory ``relative_to``."""
        parts = [f"# {self.title}"]
        for block in self.blocks:
            if isinstance(block, Heading):
                parts.append(f"{'#' * (block.level + 1)} {block.text}")
            elif isinstance(block, Paragraph):
                parts.append(block.text)
            elif isinstance(block, Table):
                parts.append(_markdown_table(block))
            else:
                link = Path(_relative(block.path, relative_to)).as_posix()
                parts.append(f"![{block.caption}]({link})\n\n*{block.caption}*")
        return "\n\n".join(parts) + "\n"

    def html(self) -> str:
        """One HTML page with every figure embedded (base64 PNG)."""
        body = [f"<h1>{html.escape(self.title)}</h1>"]
        for block in self.blocks:
            if isinstance(block, Heading):
                level = min(block.level + 1, 6)
                body.append(f"<h{level}>{html.escape(block.text)}</h{level}>")
            elif isinstance(block, Paragraph):
                body.append(f"<p>{_inline(block.text)}</p>")
            elif isinstance(block, Table):
                body.append(_html_table(block))
            else:
                data = base64.b64encode(block.path.read_bytes()).decode("ascii")
                body.append(f'<figure><img alt="{html.escape(block.caption)}" src="data:image/png;base64,{data}">'
                            f"<figcaption>{html.escape(block.caption)}</figcaption></figure>")
        return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{html.escape(self.title)}"
                f"</title><style>{STYLE}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")


STYLE = ("body{font-family:sans-serif;max-width:70em;margin:2em auto;padding:0 1em;line-height:1.4}"
         "table{border-collapse:collapse;margin:1em 0;font-size:.85em}"
         "td,th{border:1px solid #ccc;padding:.2em .5em;text-align:left;vertical-align:top}"
         "th{background:#f3f3f3}figure{display:inline-block;margin:.5em}img{max-width:34em}"
         "figcaption{font-size:.85em;color:#444}code{background:#f3f3f3;padding:0 .2em}")


def _markdown_table(table: Table) -> str:
    def row(cells: Sequence[str]) -> str:
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"

    return "\n".join([row(table.header), row(["---"] * len(table.header))] + [row(r) for r in table.rows])


def _html_table(table: Table) -> str:
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in table.header)
    rows = "".join("<tr>" + "".join(f"<td>{_inline(str(c))}</td>" for c in r) + "</tr>" for r in table.rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>"


def _inline(text: str) -> str:
    """Escaped text with Markdown's `code` and **bold** kept."""
    escaped = html.escape(text)
    out, code, bold = [], False, False
    i = 0
    while i < len(escaped):
        if escaped[i] == "`":
            out.append("</code>" if code else "<code>")
            code = not code
            i += 1
        elif escaped.startswith("**", i) and not code:
            out.append("</b>" if bold else "<b>")
            bold = not bold
            i += 2
        else:
            out.append(escaped[i])
            i += 1
    return "".join(out) + ("</code>" if code else "") + ("</b>" if bold else "")


def _relative(path: Path, start: Path) -> str:
    import os

    return os.path.relpath(path, start)

"""A self-contained HTML report: headings, paragraphs, tables and PNG figures embedded as
base64, one file that opens in any browser with nothing beside it."""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from pathlib import Path

from ..io.atomic import write_atomic

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
th { background: #f0f0f0; text-align: center; } td.text { text-align: left; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.9em; color: #555; }
.bad { background: #fdd; } .note { color: #555; font-size: 0.9em; }
"""


# marks the body with how many embedded figures decoded, for a headless browser's check
_LOADED = ("window.addEventListener('load', function () { var n = 0; for (var i = 0; i < document.images.length;"
           " i++) { if (document.images[i].naturalWidth > 0) n++; } document.body.setAttribute('data-figures', n);"
           " });")


class HtmlReport:
    """Build the report piece by piece, then :meth:`write` it."""

    def __init__(self, title: str) -> None:
        self.title = title
        self.parts: list[str] = [f"<h1>{html.escape(title)}</h1>"]

    def heading(self, text: str) -> None:
        self.parts.append(f"<h2>{html.escape(text)}</h2>")

    def paragraph(self, text: str, *, note: bool = False) -> None:
        cls = ' class="note"' if note else ""
        self.parts.append(f"<p{cls}>{html.escape(text)}</p>")

    def table(self, headers: Sequence[str], rows: Sequence[Sequence[object]], *, caption: str = "",
              flagged: Sequence[Sequence[bool]] | None = None) -> None:
        """A table; ``flagged[i][j]`` marks a cell that misses its bar."""
        out = ["<table>"]
        if caption:
            out.append(f"<caption>{html.escape(caption)}</caption>")
        out.append("<tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in headers) + "</tr>")
        for i, row in enumerate(rows):
            cells = []
            for j, value in enumerate(row):
                classes = []
                if isinstance(value, str) and not _numeric(value):
                    classes.append("text")
                if flagged is not None and flagged[i][j]:
                    classes.append("bad")
                cls = f' class="{" ".join(classes)}"' if classes else ""
                cells.append(f"<td{cls}>{html.escape(str(value))}</td>")
            out.append("<tr>" + "".join(cells) + "</tr>")
        out.append("</table>")
        self.parts.append("\n".join(out))

    def figure(self, png: str | Path, caption: str) -> None:
        data = base64.b64encode(Path(png).read_bytes()).decode("ascii")
        self.parts.append(f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
                          f"<figcaption>{html.escape(caption)}</figcaption></figure>")

    def render(self) -> str:
        body = "\n".join(self.parts)
        return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{html.escape(self.title)}'
                f"</title><style>{_STYLE}</style></head><body>\n{body}\n<script>{_LOADED}</script>\n"
                "</body></html>\n")

    def write(self, path: str | Path, *, overwrite: bool = False) -> Path:
        text = self.render().encode("utf-8")
        return write_atomic(path, lambda fh: fh.write(text), overwrite=overwrite)


def _numeric(text: str) -> bool:
    try:
        float(text.replace("%", "").replace("+", "").replace("−", "-"))
        return True
    except ValueError:
        return False

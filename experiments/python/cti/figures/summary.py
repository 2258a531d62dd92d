"""The section of an experiment's summary.md that links its publication figures, replaced on
every run."""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

import matplotlib

from .folders import Experiment
from .style import Figure

SUMMARY_BEGIN = "<!-- figures.py: begin -->"
SUMMARY_END = "<!-- figures.py: end -->"


def summary_section(exp: Experiment, figs: list[Figure], figures_dir: Path) -> str:
    rel = os.path.relpath(figures_dir, exp.folder)
    lines = [SUMMARY_BEGIN, "", "## Publication figures", "",
             f"PDF (vector) and PNG, drawn by `scripts/figures.py` (matplotlib {matplotlib.__version__}) from this "
             "folder's result files; each caption says what the points and bars are. The SVG figures above are "
             "cti's own quick look.", ""]
    for f in figs:
        png = f"{rel}/{f.stem}.png"
        pdf = f"{rel}/{f.stem}.pdf"
        lines += [f"**{f.stem}**: {_md(f.caption)} ([PDF]({pdf}))", "", f"![{_md(f.caption.split('. ')[0])}]({png})", ""]
    lines.append(SUMMARY_END)
    return "\n".join(lines) + "\n"


def _md(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def update_summary(summary: Path, section: str) -> None:
    """Replaces this script's section of summary.md, or adds it before the metric glossary."""
    text = summary.read_text(encoding="utf-8") if summary.exists() else ""
    pattern = re.compile(re.escape(SUMMARY_BEGIN) + r".*?" + re.escape(SUMMARY_END) + r"\n?", re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _: section, text, count=1)
    elif "\n## Metrics\n" in text:
        head, _, tail = text.partition("\n## Metrics\n")
        text = head.rstrip("\n") + "\n\n" + section + "\n## Metrics\n" + tail
    else:
        text = text.rstrip("\n") + ("\n\n" if text else "") + section
    fd, tmp = tempfile.mkstemp(prefix=".summary.md.", dir=summary.parent)
    with os.fdopen(fd, "w", encoding="utf-8") as out:
        out.write(text)
    os.replace(tmp, summary)

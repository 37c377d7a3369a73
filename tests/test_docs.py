"""Every reference to a document points at a file in this repository: the docs' links, the
``docs/...`` paths cited in code, layout files and command-line output; nothing cites a file
that only its developers have."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = [p for pattern in ("python/**/*.py", "plugins/**/*.py", "plugins/**/*.txt", "cpp/**/*.hpp", "cpp/**/*.cpp",
                             "benchmarks/*.py", "docs/*.md", "README.md", "examples/**/*.md", "examples/**/*.py")
           for p in ROOT.glob(pattern)]
CITED = re.compile(r"docs/[A-Za-z0-9_.-]+\.md")
LINK = re.compile(r"\]\(([^)#\s]+\.(?:md|png|gif|csv))(?:#[^)]*)?\)")


def test_the_sources_were_found():
    assert len(SOURCES) > 100 and ROOT / "docs" / "algorithms.md" in SOURCES


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_cited_document_exists(path):
    text = path.read_text(encoding="utf-8", errors="replace")
    missing = sorted({cited for cited in CITED.findall(text) if not (ROOT / cited).is_file()})
    if path.suffix == ".md":
        missing += sorted({link for link in LINK.findall(text) if "://" not in link
                           and not (path.parent / link).is_file()})
    assert not missing, f"{path.relative_to(ROOT)} cites files that do not exist: {missing}"
    assert not re.search(r"shared/design|ALGORITHMS\.md|LAYOUTS\.md", text), \
        f"{path.relative_to(ROOT)} cites a file outside the repository"

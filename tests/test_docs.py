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
#: any path to a Markdown file, with at least one directory, or a bare upper-case note name
PATHLIKE = re.compile(r"(?<![\w./-])((?:[\w.-]+/)+[\w.-]+\.md|[A-Z][A-Z_]+\.md)\b")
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
    outside = sorted({cited for cited in PATHLIKE.findall(text) if not _in_repository(cited, path)})
    assert not outside, f"{path.relative_to(ROOT)} cites files that are not in the repository: {outside}"


def _in_repository(cited, citing):
    """A cited file exists relative to the repository's root, the citing file, or docs/."""
    name = cited.lstrip("./")
    first = name.split("/")[0]
    if first == "results" or (first.isupper() and "/" in name):  # an output path (results/..., OUT/...)
        return True
    if "/" not in name:  # a bare name: anywhere in the repository
        return any(ROOT.glob(f"**/{name}"))
    return any((base / cited).is_file() for base in (ROOT, citing.parent, ROOT / "docs"))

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


# -- the parameter tables are the declarations ----------------------------------------------
BLOCK = re.compile(r"<!-- parameters: (\S+) \((sparsecoord params[^)]*)\) -->\n(.*?)<!-- /parameters -->\n", re.S)


def declared_parameters(owner):
    from sparsecoord.game import GAME_OPTIONS
    from sparsecoord.learner import get_learner

    return GAME_OPTIONS if owner == "game" else get_learner(owner).parameters


@pytest.mark.parametrize("doc", ["docs/learners.md", "docs/dynamics.md"])
def test_every_parameter_table_in_the_docs_is_its_declaration(doc):
    """Set SPARSECOORD_REGENERATE_DOCS=1 to rewrite the tables from the declarations."""
    import os

    from sparsecoord.params import markdown_table

    path = ROOT / doc
    text = path.read_text()
    blocks = list(BLOCK.finditer(text))
    assert blocks, f"{doc} has no parameter table"
    if os.environ.get("SPARSECOORD_REGENERATE_DOCS"):
        text = BLOCK.sub(lambda m: m.group(0).replace(m.group(3), markdown_table(declared_parameters(m.group(1)))),
                         text)
        path.write_text(text)
        blocks = list(BLOCK.finditer(text))
    for block in blocks:
        owner, command, table = block.groups()
        assert table == markdown_table(declared_parameters(owner)), (
            f"{doc}: the table of {owner} differs from its declaration; `{command}` prints it "
            "(or rerun with SPARSECOORD_REGENERATE_DOCS=1)")


def test_every_learner_has_its_table():
    from sparsecoord.plugins import registry

    documented = {m.group(1) for m in BLOCK.finditer((ROOT / "docs/learners.md").read_text())}
    builtin = {e.name for e in registry().learners.values() if e.source.plugin == "learners"}
    assert builtin <= documented

#!/usr/bin/python3
"""Every document reference resolves.

In README.md, docs/**/*.md and bench-results/**/*.md:
  * every relative Markdown link names a file of the repository (its '#anchor' stripped; http(s),
    mailto and in-page '#' links are not followed);
  * every repository path written in the text or in backticks (docs/X, bench-results/X, launch/X,
    tests/X, examples/X, participant/X, common/X, ...) exists, and so does every document named
    bare (protocol.md: beside the citing file, in docs/ or at the root).
In the sources (C++, Python, shell, TOML, CMake, IDL, text files):
  * every docs/... or bench-results/... document they cite exists;
  * none cites the brief's two background documents (the DESIGN and REFERENCE .md files),
    which are not in the repository (their content is in docs/architecture.md,
    docs/design-notes.md, docs/reference.md).
Everywhere: a section cited by its title, as `docs/protocol.md, "Who may write"`,
`[running.md](running.md), "Replay"` or `README "Quick start (fresh Debian 12)"`, is a heading (or
the start of one, or a bold lead-in) of that document.
README.md is at most 150 lines and holds the lines `./launch/coflux run` and `./launch/coflux test`
(its quick start; CI runs the second).

Prints each broken reference as FILE:LINE: target and exits 1 if there is any.
Usage: doc_links_test.py [REPOSITORY_ROOT]"""
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1
                       else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SELF = "tests/layering/doc_links_test.py"  # names what it checks for in its own text
README_MAX_LINES = 150
README_COMMANDS = ("./launch/coflux run", "./launch/coflux test")

# Top folders whose paths the documents may name. Not build/ or runs/: a build or a run makes them,
# and the documents name files in them as examples.
TOPS = ("docs", "bench-results", "bench", "launch", "tests", "examples", "participant", "common",
        "msgs", "runtime", "coupler", "fluid_node", "dem_node", "liggghts_node", "cmake", ".ci")
SKIP_DIRS = {".git", "build", "runs", "__pycache__"}
SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".py", ".sh", ".toml", ".txt", ".idl", ".xml", ".cmake")
SOURCE_NAMES = {"coflux", "run"}  # launch/coflux, .ci/run

LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^()\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REF_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s|$)", re.M)
PATH = re.compile(r"(?<![\w./~$-])((?:" + "|".join(re.escape(t) for t in TOPS) +
                  r")/[A-Za-z0-9_.+\-/{},]*)")
DOC_CITE = re.compile(r"(?<![\w./-])((?:docs|bench-results)/[A-Za-z0-9_./-]+\."
                      r"(?:md|txt|csv|png|svg))")
BARE_DOC = re.compile(r"(?<![\w./-])([A-Za-z0-9_-]+\.md)\b")
BACKGROUND = re.compile(r"(?<![\w./-])((?:[A-Za-z0-9_.-]+/)*(?:DESIGN|REFERENCE)\.md)")
# A section cited by title after the document: `NAME.md, "Title"`, `[x](NAME.md) "Title"`,
# `README's "Title"`. The title may start on the next line.
SECTION = re.compile(r"(?<![\w./-])(?:\[[^\]]*\]\(([^()\s]+\.md)\)|((?:[A-Za-z0-9_.-]+/)*"
                     r"[A-Za-z0-9_.-]+\.md)|(README)(?:'s)?)\)?,?[ \t]*\n?[ \t]*\(?\"([^\"\n]+)\"")


def rel(path):
    return os.path.relpath(path, ROOT).replace(os.sep, "/")


def walk(top, keep):
    for dirpath, dirs, files in os.walk(top):
        dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS and not d.startswith("build-"))
        for name in sorted(files):
            if keep(name):
                yield os.path.join(dirpath, name)


def markdown_files():
    files = [os.path.join(ROOT, "README.md")]
    for top in ("docs", "bench-results"):
        files += walk(os.path.join(ROOT, top), lambda n: n.endswith(".md"))
    return [f for f in files if os.path.isfile(f)]


def source_files():
    def keep(name):
        return name.endswith(SOURCE_SUFFIXES) or name in SOURCE_NAMES
    for path in walk(ROOT, keep):
        if rel(path) != SELF:
            yield path


def expand(path):
    """dem_node/node/dem_node.{hpp,cpp} -> both names."""
    m = re.search(r"\{([^{}]*)\}", path)
    if not m:
        return [path]
    out = []
    for alt in m.group(1).split(","):
        out += expand(path[:m.start()] + alt + path[m.end():])
    return out


def exists(path):
    return os.path.exists(os.path.join(ROOT, path))


def line_of(text, pos):
    return text.count("\n", 0, pos) + 1


_titles = {}


def titles(doc):
    """The headings of a Markdown file and the bold lead-ins of its items (`* **Title** ...`)."""
    if doc not in _titles:
        found = set()
        in_code = False
        with open(doc, encoding="utf-8") as f:
            for line in f:
                if line.lstrip().startswith("```"):
                    in_code = not in_code
                    continue
                if in_code:
                    continue
                m = re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
                if m:
                    found.add(m.group(1))
                for b in re.finditer(r"\*\*([^*]+?)\.?\*\*", line):
                    found.add(b.group(1))
        _titles[doc] = found
    return _titles[doc]


def section_ok(doc, title):
    for t in titles(doc):
        if t == title or (t.startswith(title) and t[len(title):][:2] in (": ", " (", ", ", " —")):
            return True
    return False


def cited_doc(citing, link, plain, readme):
    """The file a section citation names, or None when it is not a repository document."""
    if readme:
        return os.path.join(ROOT, "README.md")
    if link:
        return os.path.normpath(os.path.join(os.path.dirname(citing), link.split("#")[0]))
    if "/" in plain:
        return os.path.join(ROOT, plain)
    for base in (os.path.dirname(citing), os.path.join(ROOT, "docs")):  # protocol.md, "..."
        if os.path.isfile(os.path.join(base, plain)):
            return os.path.join(base, plain)
    return None


def check_sections(path, text, broken):
    for m in SECTION.finditer(text):
        link, plain, readme, title = m.groups()
        doc = cited_doc(path, link, plain, readme)
        if doc is None or not os.path.isfile(doc):
            if plain and "/" in plain and plain.split("/")[0] in TOPS:
                broken.append(f"{rel(path)}:{line_of(text, m.start())}: {plain}")
            continue
        if not section_ok(doc, title):
            broken.append(f"{rel(path)}:{line_of(text, m.start())}: {rel(doc)} \"{title}\" "
                          "(no such section)")


def check_background(path, text, broken):
    for m in BACKGROUND.finditer(text):
        if not exists(m.group(1)):
            broken.append(f"{rel(path)}:{line_of(text, m.start())}: {m.group(1)} (not in the "
                          "repository: cite docs/architecture.md, docs/design-notes.md or "
                          "docs/reference.md)")


def check_markdown(path, broken):
    here = os.path.dirname(path)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    links = list(LINK.finditer(text))
    spans = [m.span(1) for m in links]
    targets = [(m.start(), m.group(1)) for m in links]
    targets += [(m.start(), m.group(1)) for m in REF_DEF.finditer(text)]
    for pos, target in sorted(targets):
        if re.match(r"[a-z][a-z0-9+.-]*:", target, re.I) or target.startswith("#"):
            continue  # http(s), mailto; an anchor in this page
        file_part = target.split("#", 1)[0].split("?", 1)[0]
        if file_part and not os.path.exists(os.path.normpath(os.path.join(here, file_part))):
            broken.append(f"{rel(path)}:{line_of(text, pos)}: {target}")
    # Paths named in the text or in backticks, from the repository's root.
    for m in PATH.finditer(text):
        token = m.group(1).rstrip(".,;:")
        if "..." in token or any(c in token for c in "<>*"):
            continue  # a pattern (step_<K>, pressure_solver_*.cpp), not a path
        if token.count("{") != token.count("}"):
            continue
        for p in expand(token):
            p = p.rstrip(".,;:")
            if not exists(p):
                broken.append(f"{rel(path)}:{line_of(text, m.start())}: {p}")
    # A document named bare (protocol.md, README.md): beside this one, in docs/, or at the root.
    for m in BARE_DOC.finditer(text):
        name = m.group(1)
        if any(a <= m.start() < b for a, b in spans):
            continue  # a link's target, checked above
        if re.fullmatch(r"(DESIGN|REFERENCE)\.md", name):
            continue  # check_background names these
        if not any(os.path.isfile(os.path.join(base, name))
                   for base in (here, os.path.join(ROOT, "docs"), ROOT)):
            broken.append(f"{rel(path)}:{line_of(text, m.start())}: {name}")
    check_background(path, text, broken)
    check_sections(path, text, broken)


def check_source(path, broken):
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (UnicodeDecodeError, OSError):
        return
    for m in DOC_CITE.finditer(text):
        if not exists(m.group(1)):
            broken.append(f"{rel(path)}:{line_of(text, m.start())}: {m.group(1)}")
    check_background(path, text, broken)
    check_sections(path, text, broken)


def check_readme(broken):
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
        lines = f.read().splitlines()
    if len(lines) > README_MAX_LINES:
        broken.append(f"README.md:{len(lines)}: {len(lines)} lines, at most {README_MAX_LINES}")
    commands = {line.split("#", 1)[0].strip() for line in lines}
    for command in README_COMMANDS:
        if command not in commands:
            broken.append(f"README.md:1: no line `{command}` (the quick start; CI runs "
                          "`./launch/coflux test`)")


def main():
    if not os.path.isfile(os.path.join(ROOT, "README.md")):
        print(f"{ROOT}/README.md: missing")
        return 1
    broken = []
    check_readme(broken)
    for path in markdown_files():
        check_markdown(path, broken)
    for path in source_files():
        check_source(path, broken)
    for b in broken:
        print(b)
    print(f"{len(broken)} broken document reference(s)" if broken
          else "every document reference resolves")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())

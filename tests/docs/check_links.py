#!/usr/bin/env python3
"""Every link and every repository path README.md and docs/*.md name exists.

Checks, in README.md and docs/*.md:
  - Markdown links [text](target) that are not URLs: the file (relative to
    the page) exists, and a #anchor names a heading of the target page
    (GitHub's slugs: lower case, punctuation dropped, spaces as hyphens);
  - repository paths named anywhere in the text, in prose or commands
    (docs/safety.md, deploy/run_swarm.sh, core/scenario.hpp, ...): the file
    or directory exists relative to the repository root (a module or an
    executable may be named by its sources' stem: core/agent_cycle), and a
    docs/page.md#anchor, or a heading quoted after it (docs/safety.md,
    "Equations"), names a heading of that page.
Paths with placeholders (<run-directory>, *, {a,b}, $VAR) and paths of the
build tree (build/, runs/) are not checked. Prints one line per problem and
exits 1 if there is any; 0 and a count otherwise.
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parents[2]).resolve()
TOP = ("docs", "deploy", "core", "dds", "process", "sim_world", "agents", "ground_station", "tests", "fuzz",
       "bench", "idl", "ros2", ".ci")
PATH = re.compile(r"(?<![\w./-])((?:%s)/[\w.+/-]*[\w/])(#[\w-]+)?" % "|".join(re.escape(t) for t in TOP))
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


def slug(heading):
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(page):
    found, fenced = set(), False
    for line in page.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and line.startswith("#"):
            base = slug(line.lstrip("#"))
            name, n = base, 1
            while name in found:  # GitHub numbers repeated headings
                name, n = f"{base}-{n}", n + 1
            found.add(name)
    return found


def check_anchor(target, anchor, where, problems):
    if not anchor:
        return
    if target.suffix != ".md":
        problems.append(f"{where}: #{anchor} on {target.relative_to(ROOT)}, which is not a Markdown page")
    elif anchor not in anchors(target):
        problems.append(f"{where}: {target.relative_to(ROOT)} has no heading #{anchor}")


def main():
    pages = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
    problems, checked = [], 0
    for page in pages:
        lines = page.read_text(encoding="utf-8").splitlines()
        for number, line in enumerate(lines, 1):
            where = f"{page.relative_to(ROOT)}:{number}"
            for target in LINK.findall(line):
                if re.match(r"[a-z]+:", target):
                    continue
                path, _, anchor = target.partition("#")
                resolved = (page.parent / path).resolve() if path else page
                checked += 1
                if not resolved.exists():
                    problems.append(f"{where}: link to {target}: no such file")
                else:
                    check_anchor(resolved, anchor, where, problems)
            prose = re.sub(r"\]\([^)\s]+\)", "]", line)  # link targets are checked above
            for path, anchor in PATH.findall(prose):
                rest = prose[prose.find(path) + len(path):]
                if re.match(r"\.?[<*{$]", rest) or any(c in path for c in "<>*{}$"):
                    continue
                checked += 1
                resolved = ROOT / path.rstrip("/")
                # A module or an executable by its sources' name: core/agent_cycle, bench/dds_ping_pong.
                if not resolved.exists() and list(resolved.parent.glob(resolved.name + ".*")):
                    continue
                if not resolved.exists():
                    problems.append(f"{where}: names {path}: no such file or directory")
                else:
                    check_anchor(resolved, anchor.lstrip("#"), where, problems)
                    # A heading quoted after the page: docs/safety.md, "Five changes outside the filter".
                    following = rest + " " + (lines[number].strip() if number < len(lines) else "")
                    quoted = re.match(r'`?\)?,? "([^"]+)"', following)
                    if quoted and resolved.suffix == ".md":
                        check_anchor(resolved, slug(quoted.group(1)), where, problems)
    for p in problems:
        print(p)
    print(f"check_links: {checked} links and paths in {len(pages)} pages, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Fails when a function of the product is too long to read in one go.

usage: check_function_lengths.py SOURCE_DIR [--list]

Counts the lines of every function (from the first line of its signature to
its closing brace) in the product's C++ (core/, dds/, process/, agents/,
sim_world/, ground_station/: *.cpp, *.hpp) and in deploy/'s shell scripts,
and prints every one over the limit: 80 lines of C++, 60 of shell. Exit 1 if
there is one, else 0. --list prints every function with its length.

The C++ scan is lexical: comments, string and character literals are blanked,
then every brace at namespace or class scope whose header has a parameter
list opens a function (lambdas and blocks inside count to their function).
Shell functions are `name() {` up to the `}` at the same indentation.
"""
import os
import re
import sys

CPP_LIMIT = 80
SHELL_LIMIT = 60
CPP_DIRS = ["core", "dds", "process", "agents", "sim_world", "ground_station"]
# Paths left out of the check, relative to the root (none: every product file is held to the limits).
EXCLUDED = []


def blank_literals(text):
    """Comments and literals replaced by spaces, newlines kept (line numbers stay)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


CONTROL = re.compile(r"^(if|for|while|switch|catch|do|else|try)\b")
TYPE_SCOPE = re.compile(r"\b(class|struct|union|enum)\b[^()]*$")


def cpp_functions(path):
    text = blank_literals(open(path, errors="replace").read())
    # Preprocessor lines end no statement with ';': blank them, or the next
    # function's signature would start at the #include above it.
    text = re.sub(r"(?m)^[ \t]*#.*$", lambda m: " " * len(m.group(0)), text)
    stack = []  # scope kinds: namespace, class, function, block
    header_start = 0  # offset where the current statement began
    functions = []
    for i, c in enumerate(text):
        if c == "{":
            header = text[header_start:i].strip()
            inside_code = any(k[0] in ("function", "block") for k in stack)
            if inside_code:
                kind = "block"
            elif re.search(r"\bnamespace\b|extern\s*$", header) or header.endswith("extern"):
                kind = "namespace"
            elif TYPE_SCOPE.search(header) and "(" not in header.split("=")[0]:
                kind = "class"
            elif "(" in header and ")" in header and not CONTROL.match(header) and not re.search(r"=\s*$", header):
                kind = "function"
            else:
                kind = "block"
            if kind == "function":
                start = text.count("\n", 0, header_start + (len(text[header_start:i]) - len(text[header_start:i].lstrip())))
                name = re.findall(r"([~\w:]+)\s*\(", header)
                stack.append(("function", start, name[0] if name else "?"))
            else:
                stack.append((kind, 0, ""))
            header_start = i + 1
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "function":
                    end = text.count("\n", 0, i)
                    functions.append((name, start + 1, end - start + 1))
            header_start = i + 1
        elif c == ";" or (c == ":" and re.search(r"\b(public|private|protected)\s*$", text[header_start:i])):
            if not any(k[0] in ("function", "block") for k in stack):
                header_start = i + 1
    return functions


SHELL_START = re.compile(r"^(\s*)([A-Za-z_][A-Za-z0-9_]*)\s*\(\)\s*\{(.*)$")


def shell_functions(path):
    lines = open(path, errors="replace").read().split("\n")
    functions = []
    for k, line in enumerate(lines):
        m = SHELL_START.match(line)
        if not m:
            continue
        indent, name, rest = m.groups()
        if rest.rstrip().endswith("}"):
            functions.append((name, k + 1, 1))
            continue
        for j in range(k + 1, len(lines)):
            if lines[j].rstrip() == indent + "}":
                functions.append((name, k + 1, j - k + 1))
                break
    return functions


def files(root, dirs, suffixes):
    for d in dirs:
        for base, _, names in os.walk(os.path.join(root, d)):
            for name in sorted(names):
                if name.endswith(suffixes):
                    yield os.path.relpath(os.path.join(base, name), root)


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if argv else 2
    root, listing = argv[0], "--list" in argv[1:]
    too_long = []
    checked = 0
    for rel, scan, limit in [(f, cpp_functions, CPP_LIMIT) for f in files(root, CPP_DIRS, (".cpp", ".hpp"))] + \
                            [(f, shell_functions, SHELL_LIMIT) for f in files(root, ["deploy"], (".sh",))]:
        if any(rel.startswith(e) for e in EXCLUDED):
            continue
        for name, line, length in scan(os.path.join(root, rel)):
            checked += 1
            if listing:
                print(f"{length:5d}  {rel}:{line}  {name}")
            if length > limit:
                too_long.append(f"{rel}:{line}: {name} is {length} lines (limit {limit})")
    for t in too_long:
        print(t)
    print(f"check_function_lengths: {checked} functions, {len(too_long)} over the limit"
          + (f" (not checked: {', '.join(EXCLUDED)})" if EXCLUDED else ""))
    if checked < 200:
        print("check_function_lengths: fewer than 200 functions found: is the scan broken?")
        return 1
    return 1 if too_long else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

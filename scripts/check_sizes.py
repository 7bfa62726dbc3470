#!/usr/bin/env python3
"""Checks the size rules of the SDK's sources (python3 standard library only).

  - no source file under sdk/src longer than --max-file-lines (500);
  - no function in the given folders (default sdk/src/config and sdk/src/engine) longer
    than --max-function-lines (80), counted from the first line of its signature to its
    closing brace, comments and blank lines included.

Functions are found by braces: with comments, strings and character literals blanked,
a '{' at namespace or class scope whose preceding declaration ends in ')' (optionally
followed by const, noexcept, override, a trailing return type or a constructor's
initialiser list) opens a function body; lambdas and blocks inside a function count as
part of it. Cross-checked with clang-tidy's readability-function-size (LineThreshold),
which reports one line fewer for a one-line signature (it counts from the line after the
signature's first): expand_robot 33 here vs 32, check_node_params 37 vs 36.

Exit status 1 when a rule is broken; every offender is printed as path:line.
"""
import argparse
import pathlib
import re
import sys

SOURCE_SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}


def blank_comments_and_strings(text):
    """Replaces comments, string and char literals by spaces, keeping line breaks."""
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
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(" " * (j - i))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


FUNCTION_TAIL = re.compile(
    r"\)\s*(const|noexcept|override|final|mutable|volatile|&|&&|\s)*"
    r"(->\s*[\w:<>,\s\*&]+)?\s*$")
INIT_LIST = re.compile(r"\)\s*:\s*[\w:]+\s*[({].*[)}]\s*$", re.S)


def functions(path):
    """Yields (name line, first line, last line) of each outermost function body."""
    text = blank_comments_and_strings(path.read_text(encoding="utf-8", errors="replace"))
    # Preprocessor lines end no declaration.
    text = re.sub(r"(?m)^[ \t]*#.*$", lambda m: " " * len(m.group(0)), text)
    stack = []  # for each open brace: True when it opens a function body
    decl_start = 0  # offset where the current declaration began
    line_of = lambda off: text.count("\n", 0, off) + 1
    inside_function = 0
    for i, c in enumerate(text):
        if c == "{":
            head = text[decl_start:i]
            is_function = False
            if inside_function == 0:
                stripped = head.strip()
                if stripped and not re.match(r"(namespace|struct|class|union|enum)\b", stripped.split("\n")[-1].strip()) \
                        and not re.search(r"\b(namespace|struct|class|union|enum)\b[^()]*$", stripped) \
                        and not stripped.endswith("="):
                    is_function = bool(FUNCTION_TAIL.search(stripped) or INIT_LIST.search(stripped))
            if is_function:
                first = decl_start + (len(head) - len(head.lstrip()))
                stack.append(("function", line_of(first)))
                inside_function += 1
            else:
                stack.append(("block", 0))
            decl_start = i + 1
        elif c == "}":
            if stack:
                kind, first_line = stack.pop()
                if kind == "function":
                    inside_function -= 1
                    yield first_line, line_of(i)
            decl_start = i + 1
        elif c == ";" and inside_function == 0:
            decl_start = i + 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", default=pathlib.Path(__file__).resolve().parent.parent, type=pathlib.Path)
    ap.add_argument("--max-file-lines", type=int, default=500)
    ap.add_argument("--max-function-lines", type=int, default=80)
    ap.add_argument("--function-dirs", nargs="*", default=["sdk/src/config", "sdk/src/engine"])
    ap.add_argument("--report", action="store_true", help="print the longest files and functions too")
    args = ap.parse_args()
    root = args.root
    broken = 0
    files = sorted(p for p in (root / "sdk/src").rglob("*") if p.suffix in SOURCE_SUFFIXES)
    sizes = []
    for p in files:
        n = p.read_text(encoding="utf-8", errors="replace").count("\n")
        sizes.append((n, p))
        if n > args.max_file_lines:
            print(f"{p.relative_to(root)}: {n} lines (over {args.max_file_lines})")
            broken += 1
    longest = []
    for d in args.function_dirs:
        for p in sorted(q for q in (root / d).rglob("*") if q.suffix in SOURCE_SUFFIXES):
            for first, last in functions(p):
                length = last - first + 1
                longest.append((length, f"{p.relative_to(root)}:{first}"))
                if length > args.max_function_lines:
                    print(f"{p.relative_to(root)}:{first}: function of {length} lines (over {args.max_function_lines})")
                    broken += 1
    if args.report:
        print("longest files:", ", ".join(f"{p.relative_to(root)} {n}" for n, p in sorted(sizes, reverse=True)[:5]))
        print("longest functions:", ", ".join(f"{w} {n}" for n, w in sorted(longest, reverse=True)[:8]))
    print(f"{len(files)} files under sdk/src, {len(longest)} functions in {', '.join(args.function_dirs)}: "
          f"{broken} over the limits")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())

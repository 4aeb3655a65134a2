#!/usr/bin/env python3
"""Lists the non-test C++ functions longer than a limit (default 100 lines).

    scripts/long_functions.py [--max LINES] [DIR_OR_FILE ...]   (default: src tools python/src)

A function's length is counted from the first line of its signature to its closing brace. The
scan matches braces after removing comments, string and character literals and preprocessor
lines: a brace opened at namespace, class or extern "C" scope after a parenthesised parameter
list (and its qualifiers, trailing return type or constructor initialiser list) is a function
body; lambdas and local classes count towards the function that holds them. Test sources
(*_test.cpp) are skipped. Prints one "file:line: name N lines" per function over the limit and
exits 1 if there is any, else prints "none over N lines" and exits 0.
"""
import argparse
import os
import re
import sys

EXTS = (".cpp", ".cc", ".hpp", ".h")
SCOPE_RE = re.compile(r"(^|[\s;}])(namespace|class|struct|union|enum)\b[^()]*$|extern\s*\"\s*\"\s*$")
QUALIFIERS_RE = re.compile(
    r"\)\s*(const|volatile|noexcept(\s*\([^()]*\))?|override|final|mutable|&|&&|\s)*"
    r"(->\s*[\w:<>,\s*&\[\]]+)?\s*$")


def strip(text):
    """text with comments, literals and preprocessor lines blanked (newlines kept)."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":  # a preprocessor line, with its continuations
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append(" \n")
                    i += 2
                    continue
                out.append(" ")
                i += 1
            continue
        if c in " \t":
            out.append(c)
            i += 1
            continue
        line_start = c == "\n"
        if text.startswith("//", i):
            while i < n and text[i] != "\n":
                out.append(" ")
                i += 1
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator: 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * max(0, j - i - 2) + (c if j - i >= 2 else ""))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def match(code, i):
    """Index of the brace closing the one at i."""
    depth = 0
    for j in range(i, len(code)):
        if code[j] == "{":
            depth += 1
        elif code[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(code) - 1


def name_of(header):
    head = re.sub(r"\s+", " ", header.split("(")[0]).strip()
    if "=" in head:  # a lambda held by a variable
        head = head.split("=")[0].strip()
    words = re.findall(r"[\w:~]+(?:operator\s*\S+)?", head)
    return words[-1] if words else "?"


def functions(code):
    """(name, first line, last line) of every function body in code."""
    found = []
    line_of = lambda k: code.count("\n", 0, k) + 1
    i, n = 0, len(code)
    header_start = 0
    scopes = 0  # transparent scopes open (namespace, class, extern "C")
    while i < n:
        c = code[i]
        if c in ";":
            header_start = i + 1
        elif c == "}":
            scopes = max(0, scopes - 1)
            header_start = i + 1
        elif c == "{":
            header = code[header_start:i]
            plain = re.sub(r"template\s*<[^{}]*?>", " ", header)
            if "(" not in plain and SCOPE_RE.search(plain):
                scopes += 1
                header_start = i + 1
            elif "(" in plain and (QUALIFIERS_RE.search(plain) or
                                   re.search(r"\)\s*:\s*[\s\S]*[)}]\s*$", plain)):
                end = match(code, i)
                start = header_start + len(header) - len(header.lstrip())
                found.append((name_of(plain), line_of(start), line_of(end)))
                i = end
                header_start = end + 1
            elif "(" in plain and re.search(r"\)\s*:", plain):  # brace init in an initialiser list
                i = match(code, i)
            else:  # an initialiser or a block of data
                i = match(code, i)
                header_start = i + 1
        i += 1
    return found


def sources(paths):
    for p in paths:
        if os.path.isfile(p):
            yield p
            continue
        for root, _, files in os.walk(p):
            for f in sorted(files):
                if f.endswith(EXTS) and not re.search(r"_test\.(cpp|cc)$", f):
                    yield os.path.join(root, f)


SELF_TEST = r'''
#include <x>
#define BRACE {
namespace a { namespace {
struct S {
  int x{0};
  S(int v) : x{v}, y(v) {
    body();
  }
  int f() const noexcept { return "}{"[0] + '}'; }
  int y;
};
}  // namespace
/* } */ auto g(int q) -> int {
  auto l = [&](int z) { return z; };  // }
  const char* r = R"x( } )x";
  return l(q);
}
enum class E : int { a, b };
const int table[] = {1, 2, 3};
template <class T> void h(T t) {
  if (t) {
  }
}
}  // namespace a
extern "C" {
int c_fn(void) {
  return 0;
}
}
'''


def self_test():
    """The scan on a source that holds each construct it must see through."""
    got = [(n, last - first + 1) for n, first, last in functions(strip(SELF_TEST))]
    want = [("S", 3), ("f", 1), ("g", 5), ("h", 4), ("c_fn", 3)]
    if got != want:
        print(f"self-test failed: found {got}, expected {want}")
        return 1
    print("self-test passed")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=100, help="lines (default 100)")
    ap.add_argument("--self-test", action="store_true", help="check the scan on a fixed source")
    ap.add_argument("paths", nargs="*")
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    paths = args.paths or [os.path.join(root, d) for d in ("src", "tools", "python/src")]
    over = []
    for path in sources(paths):
        with open(path, encoding="utf-8") as f:
            code = strip(f.read())
        for name, first, last in functions(code):
            if last - first + 1 > args.max:
                over.append((os.path.relpath(path, root), first, name, last - first + 1))
    for path, line, name, length in sorted(over, key=lambda o: -o[3]):
        print(f"{path}:{line}: {name} {length} lines")
    if over:
        print(f"{len(over)} function(s) over {args.max} lines: split them into named steps")
        return 1
    print(f"none over {args.max} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())

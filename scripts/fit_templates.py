#!/usr/bin/env python3
"""Refits the built-in forward profiles from the human-walk analysis and writes them into
src/local/forward_template.cpp. Run after any change to heel-strike detection (the profiles are
relative to the detected anchor):

    python3 scripts/fit_templates.py [BUILD_DIR] [CORPUS] [--fit-user USER|all] [--only kEar,...]

It runs `walkcompass hwa CORPUS/inria-attitude --by-detail --fit-user USER` and replaces the
kPalm, kPocket (front pocket), kBackPocket, kEar and kSwing tables. USER (default Guillaume: the
other walker's traces are the check and are never fitted on) is a trace-name prefix; "all" fits
on every walker's traces (linked under one user name in a temporary folder). --only replaces
just the tables named (comma-separated). The shipped tables are fitted on Guillaume with an
older heel-strike detector (leave-one-walker-out of each: docs/research/constants-local.md). Leave-one-walker-out:
fit on each walker, build, and score the other with `walkcompass eval --by-walker`
(docs/research/constants-local.md, "Leave-one-walker-out")."""
import json, os, re, subprocess, sys, tempfile

def option(name, default):
    """--name VALUE or --name=VALUE, removed from `args`."""
    for i, a in enumerate(args):
        if a == name and i + 1 < len(args):
            value = args[i + 1]
            del args[i:i + 2]
            return value
        if a.startswith(name + "="):
            del args[i]
            return a.split("=", 1)[1]
    return default

args = sys.argv[1:]
user = option("--fit-user", "Guillaume")
only = option("--only", "")
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
build = args[0] if len(args) > 0 else os.path.join(root, "build")
corpus = args[1] if len(args) > 1 else os.environ.get(
    "WALKCOMPASS_CORPUS", os.path.join(root, "..", "shared", "data", "real"))
inria = os.path.join(os.path.abspath(corpus), "inria-attitude")
if user == "all":  # every walker under one user name: meta.json's trace renamed, the rest linked
    linked = tempfile.mkdtemp(prefix="wc_hwa_all_")
    for name in sorted(os.listdir(inria)):
        src_dir = os.path.join(inria, name)
        if not os.path.isfile(os.path.join(src_dir, "meta.json")):
            continue
        dst = os.path.join(linked, "All_" + name)
        os.mkdir(dst)
        for f in os.listdir(src_dir):
            if f != "meta.json":
                os.symlink(os.path.join(src_dir, f), os.path.join(dst, f))
        meta = json.load(open(os.path.join(src_dir, "meta.json")))
        meta["trace"] = "All_" + meta["trace"]
        json.dump(meta, open(os.path.join(dst, "meta.json"), "w"))
    inria, user = linked, "All"
out = tempfile.mkdtemp(prefix="wc_hwa_")
subprocess.run([os.path.join(build, "walkcompass"), "hwa", inria,
                "--by-detail", "--fit-user", user, "-o", out], check=True,
               stdout=subprocess.DEVNULL)
inc = open(os.path.join(out, "forward_templates.inc")).read()
rows = dict(re.findall(r'\{"([\w/]+)", \{([^}]*)\}\}', inc))
names = {"kPalm": "palm/Texting", "kPocket": "pocket/FrontPocket",
         "kBackPocket": "pocket/BackPocket", "kEar": "ear/Phoning", "kSwing": "swing/Swinging"}
path = os.path.join(root, "src", "local", "forward_template.cpp")
src = open(path).read()
if only:
    unknown = set(only.split(",")) - set(names)
    assert not unknown, f"--only: no table {sorted(unknown)} (tables: {', '.join(names)})"
    names = {k: v for k, v in names.items() if k in only.split(",")}
for const, group in names.items():
    src, n = re.subn(r"(constexpr double %s\[\] = \{)[^}]*(\};)" % const,
                     lambda m: m.group(1) + rows[group] + m.group(2), src)
    assert n == 1, const
open(path, "w").write(src)
print("updated", path, "from", out, "(fit user", user + ")")

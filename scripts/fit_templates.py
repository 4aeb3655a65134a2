#!/usr/bin/env python3
"""Refits the built-in forward profiles from the human-walk analysis and writes them into
src/local/forward_template.cpp. Run after any change to heel-strike detection (the profiles are
relative to the detected anchor):

    python3 scripts/fit_templates.py [BUILD_DIR] [CORPUS] [--fit-user USER|all]

It runs `walkcompass hwa CORPUS/inria-attitude --by-detail --fit-user USER` and replaces the
kPalm, kPocket (front pocket), kBackPocket, kEar and kSwing tables. USER (default Guillaume: the
other walker's traces are the check and are never fitted on) is a trace-name prefix; "all" fits
on every walker's traces (linked under one user name in a temporary folder). Leave-one-walker-out:
fit on each walker, build, and score the other with `walkcompass eval --by-walker`
(docs/research/constants-local.md, "Leave-one-walker-out")."""
import json, os, re, subprocess, sys, tempfile

args = [a for a in sys.argv[1:] if not a.startswith("--fit-user")]
user = "Guillaume"
for i, a in enumerate(sys.argv[1:]):
    if a == "--fit-user":
        user = sys.argv[i + 2]
        args.remove(user)
    elif a.startswith("--fit-user="):
        user = a.split("=", 1)[1]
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
for const, group in names.items():
    src, n = re.subn(r"(constexpr double %s\[\] = \{)[^}]*(\};)" % const,
                     lambda m: m.group(1) + rows[group] + m.group(2), src)
    assert n == 1, const
open(path, "w").write(src)
print("updated", path, "from", out, "(fit user", user + ")")

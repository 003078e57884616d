#!/usr/bin/env python3
"""The docs are true: every relative link in README.md and docs/*.md resolves (file and
#anchor), every file of the checkout they name (in inline code or as a command's argument:
`config/paper.yaml`, `tests/docs/check_docs.py:12`) exists, and every command line in their
shell blocks names a program that exists, a subcommand it has and only options its --help lists.

usage: check_docs.py SOURCE_DIR BUILD_DIR
Exit 0 when all hold; 1 with one line per fault, FILE:LINE: what.
"""
import glob
import os
import re
import shlex
import subprocess
import sys

SHELL_BLOCKS = {"sh", "bash", "shell", "console"}
# Our programs and where a build puts them.
PROGRAM_DIRS = {"myofemd": "server/myofemd"}
CLIENTS = {"myofem-replay", "myofem-record", "myofem-export", "myofem-monitor", "myofem-command",
           "myofem-synth", "myofem-dashboard"}
OPERATORS = {"&&", "||", "|", ";", "&", ">", ">>", "<", "2>", "(", ")"}


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"`", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def headings_and_blocks(path):
    """(anchors, shell blocks as (first line number, [lines]), prose lines as (n, text))."""
    anchors, blocks, prose = set(), [], []
    seen = {}
    fence, info, start, body = None, "", 0, []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            m = re.match(r"^(```+|~~~+)\s*(\S*)", line)
            if m and fence is None:
                fence, info, start, body = m.group(1), m.group(2).lower(), n + 1, []
                continue
            if fence is not None:
                if line.startswith(fence):
                    if info in SHELL_BLOCKS:
                        blocks.append((start, body))
                    fence = None
                else:
                    body.append(line)
                continue
            h = re.match(r"^#{1,6} (.*)$", line)
            if h:
                s = slug(h.group(1))
                k = seen.get(s, 0)
                seen[s] = k + 1
                anchors.add(s if k == 0 else f"{s}-{k}")
            prose.append((n, line))
    return anchors, blocks, prose


def check_links(path, prose, anchors_of, faults):
    for n, line in prose:
        line = re.sub(r"`[^`]*`", "", line)  # links inside inline code are not links
        for target in re.findall(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)", line):
            if re.match(r"^[a-z]+:", target):
                continue  # http:, https:, mailto:
            file_part, _, anchor = target.partition("#")
            dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) \
                if file_part else path
            if not os.path.exists(dest):
                faults.append(f"{path}:{n}: link '{target}': no such file {dest}")
                continue
            if anchor and dest.endswith(".md"):
                if anchor not in anchors_of(dest):
                    faults.append(f"{path}:{n}: link '{target}': {os.path.basename(dest)} has "
                                  f"no heading '#{anchor}'")


# The checkout's top-level folders: a word that starts with one of them names a file of ours.
TRACKED_ROOTS = ("config/", "data/", "docs/", "scripts/", "tests/", "server/", "clients/", "msgs/",
                 "bench/", "cmake/", "packaging/", "docker/", "common/", ".ci/")


def named_paths(text):
    """Files of the checkout that `text` names: words under TRACKED_ROOTS, a :LINE or trailing
    punctuation dropped; patterns and templates (*, <name>, NNNNN, {a,b}) are not names."""
    for word in re.findall(r"[\w./<>*{}-]+(?::\d+)?", text):
        word = re.sub(r":\d+$", "", word).rstrip(".,;:)")
        if not word.startswith(TRACKED_ROOTS) or re.search(r"[<>*{}]|NNNN|XXX|\.\.\.", word):
            continue
        yield word


def check_paths(path, n, text, faults):
    for word in named_paths(text):
        # A component is named without its extension (server/formats/biosig_header: .hpp and .cpp).
        if not os.path.exists(word.rstrip("/")) and not glob.glob(glob.escape(word) + ".*"):
            faults.append(f"{path}:{n}: '{word}': no such file in the checkout")


def commands(lines):
    """Simple commands (line offset, token list) of a shell block: continuations joined, comments and
    prompts dropped, split at operators."""
    joined, cur, first = [], "", None
    for i, line in enumerate(lines):
        first = i if first is None else first
        if line.rstrip().endswith("\\"):
            cur += line.rstrip()[:-1] + " "
            continue
        joined.append((first, cur + line))
        cur, first = "", None
    if cur:
        joined.append((first, cur))
    for offset, text in joined:
        text = re.sub(r"^\s*\$ ", "", text)
        lex = shlex.shlex(text, posix=True, punctuation_chars=True)
        lex.whitespace_split = True
        lex.commenters = "#"
        try:
            tokens = list(lex)
        except ValueError:  # an unbalanced quote in prose-like lines: nothing to check
            continue
        cmd = []
        for t in tokens + [";"]:
            if t in OPERATORS or set(t) <= set("&|;<>()"):
                if cmd:
                    yield offset, cmd
                cmd = []
            else:
                cmd.append(t)


def benchmarks_built(build):
    """Whether `build` was configured with the benchmarks (MYOFEM_BUILD_BENCH, default ON)."""
    try:
        cache = open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8").read()
    except OSError:
        return True
    return not re.search(r"^MYOFEM_BUILD_BENCH:BOOL=OFF$", cache, re.M)


def program_path(token, source, build):
    """The file a command's first word runs, if it is one of ours; None otherwise."""
    name = os.path.basename(token)
    if name in PROGRAM_DIRS:
        return os.path.join(build, PROGRAM_DIRS[name], name), "binary"
    if name in CLIENTS:
        return os.path.join(build, "clients", name), "binary"
    if token.startswith("build/bench/"):
        if not benchmarks_built(build):
            # A build without the benchmarks (./scripts/test's): the program's source must
            # exist; .ci/run builds them and checks their options again.
            return os.path.join(source, "bench", name + ".cpp"), "source"
        return os.path.join(build, "bench", name), "binary"
    for folder in ("scripts/", "bench/", "./scripts/", ".ci/"):
        if token.startswith(folder):
            return os.path.join(source, token.lstrip("./") if not token.startswith(".ci")
                                else token), "script"
    return None, None


help_cache = {}


def help_options(binary, chain):
    """The options a program's --help lists (after its subcommands `chain`), its subcommands,
    and its exit status."""
    key = (binary, tuple(chain))
    if key not in help_cache:
        argv = [binary] + list(chain) + ["--help"]
        out = subprocess.run(argv, capture_output=True, text=True, timeout=30)
        text = out.stdout + out.stderr
        subs = set()
        m = re.search(r"^Subcommands:\n((?:  .*\n?)*)", text, re.M)
        if m:
            subs = {l.split()[0] for l in m.group(1).splitlines() if l.strip()}
        help_cache[key] = (set(re.findall(r"(?<![\w-])(--?[A-Za-z][\w-]*)", text)), subs, out.returncode)
    return help_cache[key]


def option_names(args):
    for a in args:
        a = a.lstrip("[(")
        if a == "--" or not a.startswith("-") or re.match(r"^-[0-9.]", a):
            continue
        name = re.split(r"[=\]\)|,]", a)[0]
        if name and name != "-":
            yield name


def check_command(path, n, cmd, source, build, faults):
    while cmd and re.match(r"^[A-Za-z_][A-Za-z0-9_]*=", cmd[0]):
        cmd = cmd[1:]  # VAR=value prefixes
    if not cmd:
        return
    exe, kind = program_path(cmd[0], source, build)
    if exe is None:
        return
    if not os.path.exists(exe):
        faults.append(f"{path}:{n}: '{cmd[0]}': {exe} does not exist")
        return
    args = cmd[1:]
    if kind == "source":
        return  # a benchmark not built: its options are checked where it is
    if kind == "script":
        text = open(exe, encoding="utf-8", errors="replace").read()
        for o in option_names(args):
            if o not in text:
                faults.append(f"{path}:{n}: '{cmd[0]} {o}': the script takes no {o}")
        return
    options, subs, _ = help_options(exe, [])
    chain = []  # subcommands, nested as `myofemd mesh fusiform`
    while subs:
        if not args or args[0] not in subs:
            if not any(a in ("--help", "-h", "--version") for a in args):
                faults.append(f"{path}:{n}: '{' '.join([cmd[0]] + chain)}' needs a subcommand "
                              f"of {', '.join(sorted(subs))}; got '{args[0] if args else ''}'")
            return
        chain.append(args[0])
        args = args[1:]
        options, subs, _ = help_options(exe, chain)
    sub = " ".join(chain)
    for o in option_names(args):
        if o not in options and o not in ("--help", "-h", "--version"):
            faults.append(f"{path}:{n}: '{os.path.basename(exe)}{' ' + sub if sub else ''} {o}':"
                          f" no such option in its --help")


def main():
    source, build = sys.argv[1], sys.argv[2]
    os.chdir(source)
    docs = ["README.md"] + sorted(os.path.join("docs", f) for f in os.listdir("docs")
                                  if f.endswith(".md"))
    parsed = {}

    def anchors_of(p):
        p = os.path.normpath(p)
        if p not in parsed:
            parsed[p] = headings_and_blocks(p)
        return parsed[p][0]

    faults, count = [], 0
    for d in docs:
        anchors_of(d)
        _, blocks, prose = parsed[os.path.normpath(d)]
        check_links(d, prose, anchors_of, faults)
        for n, line in prose:
            for code in re.findall(r"`([^`]+)`", line):
                check_paths(d, n, code, faults)
        for start, lines in blocks:
            for offset, cmd in commands(lines):
                count += 1
                check_command(d, start + offset, cmd, source, build, faults)
                for arg in cmd[1:]:
                    check_paths(d, start + offset, arg, faults)
    for f in faults:
        print(f)
    print(f"{len(docs)} documents, {count} command lines: {len(faults)} faults")
    return 1 if faults else 0


if __name__ == "__main__":
    sys.exit(main())

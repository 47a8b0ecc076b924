#!/usr/bin/env python3
"""Worst-case stack of a planning cycle, from gcc's call graph.

Usage: stack-bound.py DIR
DIR holds the .ci (-fcallgraph-info=su) and .su (-fstack-usage) files of
every .c in src/core and src/planners, compiled as the library is.

It fails (exit 1) when a function there is recursive (directly, mutually or
through a function pointer), uses a stack of unbounded size, or is called
through a pointer it cannot resolve; otherwise it prints the bound for each
entry (mcp_planner_plan on the caller's thread, worker_main on each worker
thread) and the deepest path.

Calls through a pointer are resolved by the member called: `ops->plan(...)`
may reach every function of these folders that is taken by address and
named *_plan (blind_plan, uct_plan, ...). That is the convention the
planners' tables follow; a function taken by address that no call site
resolves to is an error, so a new table entry cannot slip past the check.
Calls that leave the folders (the domain's advance and validate, the clock,
the C library, pthreads) are not in the bound; they are listed.
"""
import collections
import glob
import os
import re
import sys

# Members called through a pointer whose targets live outside these
# folders: the domain, the clock, a caller's discrepancy generator.
EXTERNAL_MEMBERS = {
    "advance": "the domain's advance",
    "perturb": "the domain's perturb",
    "validate": "the domain's validate",
    "now": "the clock",
    "pick": "a caller's discrepancy generator (besides the ones here)",
}
ENTRIES = ["mcp_planner_plan", "worker_main"]

NODE = re.compile(r'node: \{ title: "([^"]*)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]*)" targetname: "([^"]*)"(?: label: "([^"]*)")?')
CALLEE = re.compile(r"([A-Za-z_]\w*(?:\s*(?:->|\.)\s*[A-Za-z_]\w*|\s*\[[^\]]*\])*)\s*\(")


def strip(text):
    """C source without comments and string literals."""
    return re.sub(r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\])*"', " ", text, flags=re.S)


def short(title):
    return title.rsplit(":", 1)[-1]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    size = {}        # title -> bytes (defined here)
    kind = {}        # title -> static / dynamic / dynamic,bounded
    where = {}       # title -> source file
    edges = collections.defaultdict(set)
    indirect = []    # (caller, file, line, col)
    for ci in sorted(glob.glob(os.path.join(d, "*.ci"))):
        for line in open(ci):
            m = NODE.search(line)
            if m:
                title, label = m.groups()
                parts = label.split("\\n")
                if len(parts) >= 3 and "bytes" in parts[2]:
                    b, k = re.match(r"(\d+) bytes \(([^)]*)\)", parts[2]).groups()
                    size[title] = int(b)
                    kind[title] = k
                    where[title] = parts[1].rsplit(":", 2)[0]
                continue
            m = EDGE.search(line)
            if m:
                src, dst, lab = m.groups()
                if dst == "__indirect_call":
                    f, ln, col = lab.rsplit(":", 2)
                    indirect.append((src, f, int(ln), int(col)))
                else:
                    edges[src].add(dst)
    errors = []
    for t, k in kind.items():
        if k != "static":
            errors.append("%s: stack of %s size (%s)" % (short(t), k, where[t]))

    # Functions of these folders taken by address.
    taken = set()
    for t, f in where.items():
        name = short(t)
        text = strip(open(f).read())
        for m in re.finditer(r"\b%s\b" % re.escape(name), text):
            rest = text[m.end():m.end() + 40].lstrip()
            before = text[max(0, m.start() - 2):m.start()].rstrip()
            if before.endswith("->") or before.endswith("."):
                continue  # a struct member of the same name
            if not rest.startswith("("):
                taken.add(t)
                break
    resolved = set()
    external = collections.defaultdict(set)
    for caller, f, ln, col in indirect:
        src = open(f).read().split("\n")[ln - 1]
        # The member called through (`ops->plan(`), else a pointer
        # parameter called by name (`task(`).
        m = re.search(r"(?:->|\.)\s*([A-Za-z_]\w*)\s*\(", src[col - 1:])
        if m:
            member = m.group(1)
        else:
            m = CALLEE.match(src[col - 1:])
            member = re.findall(r"[A-Za-z_]\w*", m.group(1))[-1] if m else None
        targets = [t for t in taken if member and
                   (short(t) == member or short(t).endswith("_" + member))]
        for t in targets:
            edges[caller].add(t)
            resolved.add(t)
        if member in EXTERNAL_MEMBERS:
            external[EXTERNAL_MEMBERS[member]].add("%s:%d" % (os.path.relpath(f), ln))
        elif not targets:
            errors.append("%s:%d: cannot resolve the call through a pointer (%s)"
                          % (os.path.relpath(f), ln, member))
    for t in sorted(taken - resolved):
        if t not in ENTRIES and short(t) not in ENTRIES:
            # Taken by address but reached by no call site here: a table
            # entry whose member name breaks the convention.
            errors.append("%s (%s) is taken by address but no call through a "
                          "pointer resolves to it" % (short(t), where[t]))

    # Recursion: any cycle among the functions defined here.
    index, low, on, stack, sccs = {}, {}, set(), [], []
    counter = [0]

    def strong(v):
        # Tarjan's algorithm with an explicit stack (no recursion here either).
        work = [(v, iter(sorted(edges.get(v, ()))))]
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        while work:
            node, it = work[-1]
            advanced = False
            for w in it:
                if w not in size:
                    continue
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(edges.get(w, ())))))
                    advanced = True
                    break
                if w in on:
                    low[node] = min(low[node], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == node:
                        break
                if len(comp) > 1 or node in edges.get(node, ()):
                    sccs.append(comp)

    for v in sorted(size):
        if v not in index:
            strong(v)
    for comp in sccs:
        errors.append("recursive: " + " -> ".join(sorted(short(c) for c in comp)))
    if errors:
        for e in errors:
            print("stack: " + e, file=sys.stderr)
        return 1

    # Deepest path from each entry (the graph is acyclic now).
    memo = {}

    def cost(v):
        todo = [(v, False)]
        while todo:
            x, ready = todo.pop()
            if x in memo:
                continue
            kids = sorted(w for w in edges.get(x, ()) if w in size)
            if ready:
                best, via = 0, None
                for w in kids:
                    if memo[w][0] > best:
                        best, via = memo[w][0], w
                memo[x] = (size[x] + best, via)
            else:
                todo.append((x, True))
                todo.extend((w, False) for w in kids if w not in memo)
        return memo[v]

    defined = {short(t): t for t in size}
    for e in ENTRIES:
        t = defined.get(e)
        if t is None:
            print("stack: entry %s not found" % e, file=sys.stderr)
            return 1
        total, _ = cost(t)
        path, x = [], t
        while x:
            path.append("%s %d" % (short(x), size[x]))
            x = memo[x][1]
        print("stack: %s: %d bytes worst case (%s)" % (e, total, " > ".join(path)))
    for what, sites in sorted(external.items()):
        print("stack: not counted: %s (%s)" % (what, ", ".join(sorted(sites))))
    print("stack: not counted: the C library and pthreads; no recursion in "
          "src/core or src/planners")
    return 0


if __name__ == "__main__":
    sys.exit(main())

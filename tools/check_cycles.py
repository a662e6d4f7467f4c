#!/usr/bin/env python3
"""Import cycles between the files of a Rust crate.

    python3 tools/check_cycles.py crates/path/src [src ...]     # exit 1 if any cycle
    python3 tools/check_cycles.py --all                         # every crate of the workspace

Nodes are the `.rs` files of one crate. There is an edge A → B when A names an item of the crate
(in a `use` declaration or as an inline path `crate::…`, `super::…`, `self::…`) that is *defined*
in B. Re-exports (`pub use`, `pub(crate) use`) are followed through to the defining file and are
not edges themselves, so a `lib.rs` or `mod.rs` that only declares modules and re-exports them is
a facade and never closes a cycle; `mod x;` declarations are not edges either. A `super::` inside
an inline module (`mod tests { use super::*; }`) refers to the file's own module.

A `use` line that carries the comment `cxx-required` is an edge cxx itself imposes (a bridge
declaration naming a Rust type); such edges are reported but do not fail the check.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ITEM_RE = re.compile(
    r"^\s*(?:pub(?:\([^)]*\))?\s+)?(?:unsafe\s+|async\s+|const\s+(?=fn))*"
    r"(struct|enum|fn|trait|type|const|static|union|mod|macro_rules!)\s+([A-Za-z_][A-Za-z0-9_]*)",
    re.M,
)
USE_RE = re.compile(r"(?<![A-Za-z0-9_])(pub(?:\s*\([^)]*\))?\s+)?use\s+([^;]+);")
INLINE_RE = re.compile(r"(?<![A-Za-z0-9_:])((?:crate|super|self)(?:::[A-Za-z_][A-Za-z0-9_]*)+)")
INLINE_MOD_RE = re.compile(r"(?<![A-Za-z0-9_])mod\s+[A-Za-z_][A-Za-z0-9_]*\s*\{")


def strip_code(text: str) -> str:
    """Comments, strings and char literals replaced by spaces (newlines kept for line numbers)."""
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
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:]) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            hashes = re.match(r"r(#*)\"", text[i:]).group(1)
            end = text.find('"' + hashes, i + 2 + len(hashes))
            end = n if end < 0 else end + 1 + len(hashes)
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(re.sub(r"[^\n]", " ", text[i : j + 1]))
            i = j + 1
        elif c == "'":
            m = re.match(r"'(\\.[^']*|[^\\'])'", text[i:])
            if m:
                out.append(" " * len(m.group(0)))
                i += len(m.group(0))
            else:
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def expand_use_tree(tree: str) -> list[list[str]]:
    """`a::{b, c::{d, e as f}, *}` → [[a,b],[a,c,d],[a,c,e],[a,*]]."""
    # `e as f` renames an import: drop the alias while the spaces still separate it (stripping
    # the spaces first would turn `task_kinematics` into a false `t as k_kinematics`).
    tree = re.sub(r"\s+as\s+[A-Za-z_][A-Za-z_0-9]*", "", tree)
    tree = re.sub(r"\s+", "", tree)

    def split_top(s: str) -> list[str]:
        parts, depth, cur = [], 0, ""
        for ch in s:
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
            if ch == "," and depth == 0:
                parts.append(cur)
                cur = ""
            else:
                cur += ch
        if cur:
            parts.append(cur)
        return parts

    def rec(s: str) -> list[list[str]]:
        if "{" in s:
            k = s.index("{")
            prefix = [p for p in s[:k].split("::") if p]
            inner = s[k + 1 : s.rindex("}")]
            res = []
            for part in split_top(inner):
                for tail in rec(part):
                    res.append(prefix + tail)
            return res
        return [[p for p in s.split("::") if p]]

    return [p for p in rec(tree) if p]


class Crate:
    def __init__(self, src: Path):
        self.src = src
        self.files: dict[tuple[str, ...], Path] = {}
        root = src / "lib.rs" if (src / "lib.rs").exists() else src / "main.rs"
        self._collect(root, ())
        self.text = {m: strip_code(p.read_text()) for m, p in self.files.items()}
        self.raw = {m: p.read_text() for m, p in self.files.items()}
        self.items = {m: {name for _, name in ITEM_RE.findall(t)} for m, t in self.text.items()}
        self.reexports: dict[tuple[str, ...], list[tuple[str, list[str]]]] = {}
        for m, t in self.text.items():
            lst = []
            for vis, tree in USE_RE.findall(t):
                if vis:
                    for segs in expand_use_tree(tree):
                        alias = re.search(r"\bas\s+([A-Za-z_0-9]+)\s*$", tree)
                        lst.append((segs[-1], segs))
            self.reexports[m] = lst

    def _collect(self, path: Path, module: tuple[str, ...]) -> None:
        self.files[module] = path
        text = strip_code(path.read_text())
        base = path.parent if path.name in ("lib.rs", "main.rs", "mod.rs") else path.parent / path.stem
        for name in re.findall(r"(?m)^\s*(?:#\[[^\]]*\]\s*)*(?:pub(?:\([^)]*\))?\s+)?mod\s+([A-Za-z_][A-Za-z0-9_]*)\s*;", text):
            for cand in (base / f"{name}.rs", base / name / "mod.rs"):
                if cand.exists():
                    self._collect(cand, module + (name,))
                    break

    def absolute(self, module: tuple[str, ...], segs: list[str], in_inline_mod: bool) -> list[str] | None:
        segs = list(segs)
        if not segs:
            return None
        cur = list(module)
        if segs[0] == "crate":
            cur, segs = [], segs[1:]
        elif segs[0] in ("super", "self"):
            skip_super = in_inline_mod
            while segs and segs[0] in ("super", "self"):
                if segs[0] == "super":
                    if skip_super:
                        skip_super = False
                    elif cur:
                        cur.pop()
                segs = segs[1:]
        elif tuple(module) + (segs[0],) in self.files:
            pass
        else:
            return None  # an external crate or a local name
        return cur + segs

    def resolve(self, abs_segs: list[str], depth: int = 0) -> tuple[str, ...] | None:
        """The module file that defines the item named by an absolute path."""
        if depth > 20:
            return None
        k = 0
        while k < len(abs_segs) and tuple(abs_segs[: k + 1]) in self.files:
            k += 1
        module = tuple(abs_segs[:k])
        rest = abs_segs[k:]
        if not rest or rest[0] in ("*", "self"):
            return module
        name = rest[0]
        if name in self.items.get(module, ()):
            return module
        for exported, target in self.reexports.get(module, []):
            if exported == name or exported == "*":
                a = self.absolute(module, target if exported != "*" else target[:-1] + [name], False)
                if a is None:
                    continue
                r = self.resolve(a, depth + 1)
                if r is not None and (exported == name or name in self.items.get(r, ())):
                    return r
        return module

    def edges(self):
        for m, t in self.text.items():
            raw_lines = self.raw[m].splitlines()
            spans = []
            for mm in INLINE_MOD_RE.finditer(t):
                start, depth, j = mm.end() - 1, 0, mm.end() - 1
                while j < len(t):
                    if t[j] == "{":
                        depth += 1
                    elif t[j] == "}":
                        depth -= 1
                        if depth == 0:
                            break
                    j += 1
                spans.append((start, j))
            inside = lambda pos: any(a <= pos <= b for a, b in spans)  # noqa: E731
            line_of = lambda pos: t.count("\n", 0, pos) + 1  # noqa: E731
            refs = []
            # the file's code outside `use` declarations, to see which re-exported names it uses
            body = USE_RE.sub(lambda u: re.sub(r"[^\n]", " ", u.group(0)), t)
            idents = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", body))
            for um in USE_RE.finditer(t):
                for segs in expand_use_tree(um.group(2)):
                    if um.group(1):
                        # A re-export is a pass-through, unless this file itself uses the name.
                        if segs[-1] == "*":
                            a = self.absolute(m, segs[:-1] + ["*"], inside(um.start()))
                            target = self.resolve(a) if a else None
                            if target is None or not (self.items.get(target, set()) & idents):
                                continue
                        elif segs[-1] not in idents:
                            continue
                    refs.append((um.start(), segs))
            for im in INLINE_RE.finditer(t):
                # inline paths inside `use` statements are already counted
                line_start = t.rfind("\n", 0, im.start()) + 1
                if re.match(r"\s*(pub(\([^)]*\))?\s+)?use\b", t[line_start : im.start()]):
                    continue
                refs.append((im.start(), im.group(1).split("::")))
            # relative paths through a child module of this file (`defaults::apply(..)` in a mod.rs)
            children = {k[-1] for k in self.files if len(k) == len(m) + 1 and k[: len(m)] == m}
            if children:
                rel = re.compile(r"(?<![A-Za-z0-9_:])((?:" + "|".join(sorted(children)) + r")(?:::[A-Za-z_][A-Za-z0-9_]*)+)")
                for rm in rel.finditer(body):
                    refs.append((rm.start(), rm.group(1).split("::")))
            for pos, segs in refs:
                a = self.absolute(m, segs, inside(pos))
                if a is None:
                    continue
                target = self.resolve(a)
                if target is None or target == m:
                    continue
                line = line_of(pos)
                allowed = "cxx-required" in (raw_lines[line - 1] if line - 1 < len(raw_lines) else "")
                yield m, target, line, allowed


def sccs(nodes, adj):
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in adj.get(v, ()):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            out.append(comp)

    sys.setrecursionlimit(10000)
    for v in nodes:
        if v not in index:
            strong(v)
    return out


def check(src: Path) -> int:
    crate = Crate(src)
    where: dict[tuple, list[str]] = {}
    adj: dict = {}
    allowed_edges = 0
    for a, b, line, allowed in crate.edges():
        rel = crate.files[a].relative_to(src)
        if allowed:
            allowed_edges += 1
            print(f"  allowed (cxx-required): {rel}:{line} -> {crate.files[b].relative_to(src)}")
            continue
        adj.setdefault(a, set()).add(b)
        where.setdefault((a, b), []).append(f"{rel}:{line}")
    bad = [c for c in sccs(list(crate.files), adj) if len(c) > 1]
    name = lambda m: str(crate.files[m].relative_to(src))  # noqa: E731
    n_edges = sum(len(v) for v in adj.values())
    if not bad:
        print(f"{src}: {len(crate.files)} files, {n_edges} edges, no cycle")
        return 0
    print(f"{src}: {len(bad)} cycle(s)")
    for comp in bad:
        members = set(comp)
        print("  cycle among: " + ", ".join(sorted(name(m) for m in comp)))
        for a in sorted(comp):
            for b in sorted(adj.get(a, ())):
                if b in members:
                    print(f"    {name(a)} -> {name(b)}  ({', '.join(where[(a, b)][:3])})")
    return 1


def main(argv: list[str]) -> int:
    if argv == ["--all"]:
        root = Path(__file__).resolve().parent.parent
        dirs = [root / "src"] + sorted(p.parent for p in (root / "crates").glob("*/src/lib.rs"))
        dirs += sorted(p.parent for p in (root / "crates").glob("*/src/main.rs"))
    else:
        dirs = [Path(a) for a in argv]
    if not dirs:
        print(__doc__)
        return 2
    return max(check(d) for d in dirs)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""LS-DYNA keyword deck reader (crash subset) into a :class:`~warpcrash.builder.ModelBuilder`.

Format: fixed columns (10-wide fields; *NODE I8,3E16,2I8; element cards I8), comma free format,
long format (``*KEYWORD LONG=Y`` or a ``+`` suffix: 20-wide fields) and I10 (``%`` suffix), ``$``
comments, ``_TITLE``/``_ID`` option cards, the LS-PrePost "ten nodes format" for solids,
*INCLUDE, *INCLUDE_PATH, *INCLUDE_TRANSFORM with *DEFINE_TRANSFORMATION, *PARAMETER (R/I/C,
``&name``, ``-&name``), *PARAMETER_EXPRESSION (own arithmetic parser, no eval), *PARAMETER_LOCAL,
*PARAMETER_DUPLICATION, encrypted blocks skipped with a warning, *END.

Decks are untrusted: nothing in them is executed; includes resolve to regular files only.
Errors name file, line, keyword and field. Keywords not supported yet are listed once each in a
warning (count and first line); ``strict=True`` makes that an error.
"""
from __future__ import annotations

import math
import os
import re
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..builder import ModelBuilder
from ..errors import InputError
from .expression import ExpressionError, evaluate

MAX_INCLUDE_DEPTH = 20


@dataclass
class Card:
    text: str
    file: str
    line: int


@dataclass
class Transform:
    """*INCLUDE_TRANSFORM: id offsets and a coordinate map (4x4 affine) for one include."""

    offsets: dict = field(default_factory=dict)  # node, elem, part, mat, set, curve, sec
    matrix: np.ndarray = field(default_factory=lambda: np.eye(4))

    def off(self, kind: str) -> int:
        return int(self.offsets.get(kind, 0))

    def point(self, xyz: np.ndarray) -> np.ndarray:
        return xyz @ self.matrix[:3, :3].T + self.matrix[:3, 3]

    def vector(self, v: np.ndarray) -> np.ndarray:
        return v @ self.matrix[:3, :3].T

    def combine(self, inner: "Transform") -> "Transform":
        t = Transform({k: self.off(k) + inner.off(k) for k in set(self.offsets) | set(inner.offsets)})
        t.matrix = self.matrix @ inner.matrix
        return t


class Scope:
    """Parameter scope of one file: its *PARAMETER_LOCAL values, then its includer's, then globals."""

    def __init__(self, reader: "DeckReader", parent: "Scope | None"):
        self.reader, self.parent, self.local = reader, parent, {}

    def lookup(self, name: str):
        key = name.lower()
        s = self
        while s is not None:
            if key in s.local:
                return s.local[key]
            s = s.parent
        if key in self.reader.globals:
            return self.reader.globals[key]
        raise KeyError(name)


class DeckReader:
    """Reads a deck (and its includes) into a ModelBuilder."""

    def __init__(self, builder: ModelBuilder | None = None, strict: bool = False):
        self.b = builder or ModelBuilder()
        self.strict = strict
        self.globals: dict = {}
        self.duplication = 1  # *PARAMETER_DUPLICATION DFLAG: 1 warn + keep first (LS-DYNA default)
        self.include_paths: list[str] = []
        self.transforms: dict[int, Transform] = {}
        self.unsupported: dict[str, list] = {}
        self.warnings: list[str] = []
        self._deferred = []
        self._sections_deferred = []  # sections resolved after the whole deck (*INTEGRATION_BEAM may follow)
        self._stack: list[str] = []
        self.long = False
        self.i10 = False
        self.element_cards: list = []  # (keyword, element ids, node ids (n, k), file, lines) for checks
        self.part_cards: dict = {}  # pid -> (file, line, mid, secid)
        self.titles: list[str] = []
        self._hg_default = None
        self.control_shell: dict = {}
        self.control_contact: dict = {}
        self.integration_beam: dict = {}  # IRID -> (W, TF, D, TW) of ICST 5 sections
        self.coordinate_systems: dict = {}
        self.wall_count = 0
        self._gravity = {}
        self._table = None  # the *DEFINE_TABLE whose *DEFINE_CURVE blocks are being read

    # ------------------------------------------------------------------ files and blocks
    def read(self, path: str) -> ModelBuilder:
        self._read_file(os.path.abspath(path), Scope(self, None), Transform(), 0)
        self._table_cut("the end of the deck")
        for kw, where in self.unsupported.items():
            msg = f"{kw}: not supported yet, {len(where)} block(s) ignored (first at {where[0]})"
            if self.strict:
                raise InputError(msg + " (--strict)")
            self._warn(msg)
        for fn in self._sections_deferred:
            fn()
        self._check_references()
        self._apply_control_shell()
        for fn in self._deferred:
            fn()
        if self._gravity:
            curves = {lc for lc, _ in self._gravity.values()}
            if len(curves) > 1:
                raise InputError("*LOAD_BODY: different curves per direction are not supported yet")
            g = [0.0, 0.0, 0.0]
            for axis, (lc, sf) in self._gravity.items():
                g[axis] = -sf  # LS-DYNA: a positive body load accelerates towards -axis (gravity)
            self.b.set_gravity(*g, lcid=curves.pop())
        return self.b

    def _check_references(self) -> None:
        """Elements referencing undefined nodes, parts without material or section: named with the
        file and line of the card at fault."""
        ids = np.concatenate(self.b._node_ids) if self.b._node_ids else np.zeros(0, np.int64)
        for kw, eids, conn, path, lines in self.element_cards:
            bad = ~np.isin(conn, ids) & (conn > 0)
            if bad.any():
                k = int(np.argmax(bad.any(axis=1)))
                raise InputError(f"{path}:{lines[k]}: *{kw}: element {int(eids[k])} references node {int(conn[k][bad[k]][0])}, which is not defined")
        for pid, (path, line, mid, secid) in self.part_cards.items():
            if mid not in self.b.materials:
                raise InputError(f"{path}:{line}: *PART: part {pid} has no material: MID {mid} is not defined")
            if secid not in self.b.sections:
                raise InputError(f"{path}:{line}: *PART: part {pid} has no section: SECID {secid} is not defined")

    def _apply_control_shell(self) -> None:
        from ..sections import thickness_rule

        cs = self.control_shell
        for sec in self.b.sections.values():
            if not isinstance(sec, dict) or sec.get("kind") != "shell":
                continue
            if cs.get("istupd", 0) in (1, 2, 3, 4):
                sec["istupd"] = True
            if int(cs.get("intgrd", 0)) == 1 and sec["nip"] > 1:
                sec["z"], sec["w"] = thickness_rule(sec["nip"], "lobatto")

    def _table_cut(self, what: str) -> None:
        """A *DEFINE_TABLE must be followed by one *DEFINE_CURVE per value: refuse anything else."""
        t = self._table
        if t is not None:
            raise InputError(f"{t['where']} {t['tbid']}: {len(t['values'])} values need as many *DEFINE_CURVE blocks "
                             f"right after it; {len(t['ids'])} came before {what}")

    def _warn(self, msg: str) -> None:
        self.warnings.append(msg)
        warnings.warn(msg, stacklevel=3)

    def _resolve(self, name: str, here: str, card: Card) -> str:
        name = name.strip().strip('"')
        if not name:
            raise InputError(f"{card.file}:{card.line}: *INCLUDE: empty file name")
        if re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*://", name):
            raise InputError(f"{card.file}:{card.line}: *INCLUDE: {name!r} is not a file (only files are included)")
        cands = [name] if os.path.isabs(name) else [os.path.join(d, name) for d in [os.path.dirname(here)] + self.include_paths]
        for c in cands:
            if os.path.isfile(c):
                return os.path.abspath(c)
        raise InputError(f"{card.file}:{card.line}: *INCLUDE: file {name!r} not found")

    def _read_file(self, path: str, scope: Scope, tr: Transform, depth: int) -> None:
        if depth > MAX_INCLUDE_DEPTH:
            raise InputError(f"{path}: includes nested deeper than {MAX_INCLUDE_DEPTH}")
        if path in self._stack:
            raise InputError(f"{path}: includes itself (through {' -> '.join(os.path.basename(p) for p in self._stack)})")
        self._stack.append(path)
        with open(path, "rb") as fh:
            raw = fh.read()
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            text = raw.decode("latin-1")
        kw, kw_line, cards = None, 0, []
        encrypted = False
        for ln, line in enumerate(text.splitlines(), start=1):
            if encrypted:
                if line.startswith("-----END PGP MESSAGE"):
                    encrypted = False
                continue
            if line.startswith("-----BEGIN PGP MESSAGE"):
                self._warn(f"{path}:{ln}: encrypted block skipped")
                encrypted = True
                continue
            if line.startswith("$"):
                continue
            if line.startswith("*"):
                if kw is not None:
                    if self._block(kw, cards, path, kw_line, scope, tr, depth) == "end":
                        kw = None
                        break
                kw, kw_line, cards = line[1:].rstrip(), ln, []
                continue
            if kw is not None:
                if "$" in line and not kw.upper().startswith(("TITLE", "PART", "KEYWORD")):
                    line = line.split("$", 1)[0]
                cards.append(Card(line.rstrip("\r\n"), path, ln))
        if kw is not None:
            self._block(kw, cards, path, kw_line, scope, tr, depth)
        self._stack.pop()

    def _block(self, head: str, cards, path, line, scope, tr, depth):
        words = head.split()
        name = words[0].upper() if words else ""
        rest = " ".join(words[1:]).lower()
        long = self.long
        i10 = self.i10
        if name.endswith("+"):
            name, long = name[:-1], True
        elif name.endswith("%"):
            name, i10 = name[:-1], True
        elif name.endswith("-"):
            name, long = name[:-1], False
        while cards and not cards[-1].text.strip():
            cards.pop()
        ctx = Ctx(self, name, cards, scope, tr, long, i10, path, line, rest)
        if name == "END":
            return "end"
        if name == "KEYWORD":
            if re.search(r"long\s*=\s*y", head, re.I):
                self.long = True
            if re.search(r"i10\s*=\s*y", head, re.I):
                self.i10 = True
            return None
        if name.startswith("INCLUDE"):
            self._include(ctx, depth)
            return None
        if re.sub(r"_TITLE$", "", name) != "DEFINE_CURVE":
            self._table_cut(f"*{name} at {os.path.basename(path)}:{line}")
        handler = HANDLERS.get(name)
        if handler is None:
            base = re.sub(r"_(TITLE|ID)$", "", name)
            handler = HANDLERS.get(base)
            if handler is not None:
                ctx.option = name[len(base) + 1:]
                ctx.name = base
        if handler is None:
            self.unsupported.setdefault("*" + name, []).append(f"{os.path.basename(path)}:{line}")
            return None
        handler(ctx)
        return None

    def _include(self, c: "Ctx", depth: int) -> None:
        if c.name == "INCLUDE_PATH" or c.name == "INCLUDE_PATH_RELATIVE":
            for card in c.cards:
                d = card.text.strip()
                if d:
                    self.include_paths.append(d if os.path.isabs(d) else os.path.join(os.path.dirname(c.path), d))
            return
        if c.name == "INCLUDE":
            for card in c.cards:
                if card.text.strip():
                    self._read_file(self._resolve(card.text, c.path, card), Scope(self, c.scope), c.tr, depth + 1)
            return
        if c.name == "INCLUDE_TRANSFORM":
            if len(c.cards) < 2:
                raise InputError(f"{c.path}:{c.line}: *INCLUDE_TRANSFORM: needs the file name and offset cards")
            fname = self._resolve(c.cards[0].text, c.path, c.cards[0])
            o = c.ints(1, ["idnoff", "ideoff", "idpoff", "idmoff", "idsoff", "idfoff", "iddoff"])
            inner = Transform(dict(node=o[0], elem=o[1], part=o[2], mat=o[3], set=o[4], curve=o[5]))
            if len(c.cards) > 2:
                inner.offsets["sec"] = c.ints(2, ["idroff"])[0]
            if len(c.cards) > 3:
                fm, ft, fl = c.floats(3, ["fctmas", "fcttim", "fctlen"], [1.0, 1.0, 1.0])
                if any(abs(v - 1.0) > 0 and v != 0.0 for v in (fm, ft, fl)):
                    raise InputError(f"{c.path}:{c.cards[3].line}: *INCLUDE_TRANSFORM: unit conversion factors are not supported yet")
            if len(c.cards) > 4:
                tid = c.ints(4, ["tranid"])[0]
                if tid:
                    if tid not in self.transforms:
                        raise InputError(f"{c.path}:{c.cards[4].line}: *INCLUDE_TRANSFORM: *DEFINE_TRANSFORMATION {tid} is not defined (define it before the include)")
                    inner.matrix = self.transforms[tid].matrix.copy()
            self._read_file(fname, Scope(self, c.scope), c.tr.combine(inner), depth + 1)
            return
        self.unsupported.setdefault("*" + c.name, []).append(f"{os.path.basename(c.path)}:{c.line}")


class Ctx:
    """One keyword block: its cards and the helpers that read fields from them."""

    def __init__(self, reader, name, cards, scope, tr, long, i10, path, line, rest):
        self.r, self.name, self.cards, self.scope, self.tr = reader, name, cards, scope, tr
        self.long, self.i10, self.path, self.line, self.rest = long, i10, path, line, rest
        self.option = ""

    def where(self, card: Card) -> str:
        return f"{card.file}:{card.line}: *{self.name}"

    def split(self, k: int, widths) -> list[str]:
        card = self.cards[k]
        t = card.text
        if "," in t:
            return [s for s in t.split(",")]
        if self.long:
            widths = [20] * len(widths)
        out, pos = [], 0
        for w in widths:
            out.append(t[pos:pos + w])
            pos += w
        return out

    def value(self, text: str, card: Card, idx: int, name: str, default, kind=float):
        s = text.strip()
        if not s:
            return default
        neg = False
        if s.startswith("-&"):
            neg, s = True, s[1:]
        if s.startswith("&"):
            pname = s[1:].strip()
            try:
                v = self.scope.lookup(pname)
            except KeyError:
                raise InputError(f"{self.where(card)}: field {idx + 1} ({name}): undefined parameter {pname!r}") from None
            if isinstance(v, str):
                return v
            v = -v if neg else v
            return int(round(v)) if kind is int else float(v)
        try:
            v = float(s.replace("d", "e").replace("D", "e"))
        except ValueError:
            raise InputError(f"{self.where(card)}: field {idx + 1} ({name}): bad number {text.strip()!r}") from None
        if kind is int:
            if v != int(v):
                raise InputError(f"{self.where(card)}: field {idx + 1} ({name}): expected an integer, got {text.strip()!r}")
            return int(v)
        return v

    def floats(self, k: int, names, defaults=None, width: int = 10):
        f = self.split(k, [width] * len(names))
        defaults = defaults or [0.0] * len(names)
        return [self.value(f[i] if i < len(f) else "", self.cards[k], i, n, defaults[i]) for i, n in enumerate(names)]

    def ints(self, k: int, names, defaults=None, width: int = 10):
        f = self.split(k, [width] * len(names))
        defaults = defaults or [0] * len(names)
        return [self.value(f[i] if i < len(f) else "", self.cards[k], i, n, defaults[i], int) for i, n in enumerate(names)]

    def mixed(self, k: int, spec):
        """spec: list of (name, kind, width, default)."""
        f = self.split(k, [w for _, _, w, _ in spec])
        return [self.value(f[i] if i < len(f) else "", self.cards[k], i, n, d, kind) for i, (n, kind, w, d) in enumerate(spec)]

    def need(self, n: int) -> None:
        if len(self.cards) < n:
            raise InputError(f"{self.path}:{self.line}: *{self.name}: needs {n} card(s), got {len(self.cards)}")

    def data_cards(self):
        """Cards after the option card (_TITLE: a title line; _ID: an id line)."""
        return self.cards[1:] if self.option in ("TITLE", "ID") else self.cards


# ---------------------------------------------------------------------- keyword handlers
def _parameter(c: Ctx) -> None:
    local = c.name == "PARAMETER_LOCAL"
    for k, card in enumerate(c.cards):
        t = card.text
        if "," in t:
            parts = [p for p in t.split(",")]
        else:
            w = 20 if c.long else 10
            parts = [t[i:i + w] for i in range(0, 80, w)]
        for j in range(0, len(parts) - 1, 2):
            head, val = parts[j].strip(), parts[j + 1].strip() if j + 1 < len(parts) else ""
            if not head:
                continue
            typ, pname = head[0].upper(), head[1:].strip()
            if typ not in "RIC" or not pname:
                raise InputError(f"{c.where(card)}: field {j + 1}: parameter {head!r} needs a type R, I or C and a name")
            if typ == "C":
                v = val
            else:
                v = c.value(val, card, j + 1, pname, None)
                if v is None:
                    raise InputError(f"{c.where(card)}: field {j + 2}: parameter {pname!r} has no value")
                v = float(int(round(v))) if typ == "I" else float(v)
            _define(c, card, pname, v, local)


def _define(c: Ctx, card: Card, pname: str, v, local: bool) -> None:
    key = pname.lower()
    if local:
        c.scope.local[key] = v
        return
    r = c.r
    if key in r.globals and r.globals[key] != v:
        d = r.duplication
        if d in (1, 2):
            r._warn(f"{c.where(card)}: parameter {pname!r} redefined ({'kept the first value' if d == 1 else 'new value used'})")
        if d in (1, 3):
            return
    r.globals[key] = v


def _parameter_expression(c: Ctx) -> None:
    local = "LOCAL" in c.name
    for card in c.cards:
        t = card.text
        if "," in t:
            head, expr = t.split(",", 1)
        else:
            head, expr = t[:10], t[10:]
        head = head.strip()
        if not head:
            continue
        typ, pname = head[0].upper(), head[1:].strip()
        if typ not in "RI":
            raise InputError(f"{c.where(card)}: parameter {head!r} needs type R or I")
        try:
            v = evaluate(expr, c.scope.lookup)
        except ExpressionError as err:
            raise InputError(f"{c.where(card)}: {pname}: {err}") from None
        _define(c, card, pname, float(int(round(v))) if typ == "I" else v, local)


def _parameter_duplication(c: Ctx) -> None:
    if c.cards:
        c.r.duplication = c.ints(0, ["dflag"], [1])[0] or 1


def _title(c: Ctx) -> None:
    c.r.titles.extend(card.text.strip() for card in c.cards)


def _node(c: Ctx) -> None:
    tr = c.tr
    w = [10 if c.i10 else 8, 16, 16, 16, 8, 8]
    ids, xyz = [], []
    for k, card in enumerate(c.cards):
        if not card.text.strip():
            continue
        f = c.split(k, w)
        nid = c.value(f[0], card, 0, "nid", None, int)
        if nid is None:
            raise InputError(f"{c.where(card)}: field 1 (nid): missing node id")
        ids.append(nid + tr.off("node"))
        xyz.append([c.value(f[i] if i < len(f) else "", card, i, n, 0.0) for i, n in ((1, "x"), (2, "y"), (3, "z"))])
        tc = c.value(f[4] if len(f) > 4 else "", card, 4, "tc", 0, int)
        rc = c.value(f[5] if len(f) > 5 else "", card, 5, "rc", 0, int)
        if tc or rc:
            if not (0 <= tc <= 7 and 0 <= rc <= 7):
                raise InputError(f"{c.where(card)}: node {nid}: TC / RC must lie in 0..7")
            dofs = NODE_CONSTRAINT_CODES[tc] + NODE_CONSTRAINT_CODES[rc]
            c.r._deferred.append(lambda n=nid + tr.off("node"), d=dofs: c.r.b.add_spc([n], *d))
    if ids:
        c.r.b.add_nodes(ids, tr.point(np.asarray(xyz, float)))


# *NODE TC / RC: 0 free, 1 x, 2 y, 3 z, 4 x+y, 5 y+z, 6 z+x, 7 all
NODE_CONSTRAINT_CODES = {0: (False, False, False), 1: (True, False, False), 2: (False, True, False), 3: (False, False, True),
                         4: (True, True, False), 5: (False, True, True), 6: (True, False, True), 7: (True, True, True)}


def _element_solid(c: Ctx) -> None:
    tr = c.tr
    w = 10 if c.i10 else 8
    ten = "ten nodes" in c.rest
    ids, pids, conn, lines = [], [], [], []
    k = 0
    cards = c.cards
    while k < len(cards):
        card = cards[k]
        if not card.text.strip():
            k += 1
            continue
        if ten:
            eid, pid = c.ints(k, ["eid", "pid"], width=w)
            if k + 1 >= len(cards):
                raise InputError(f"{c.where(card)}: element {eid}: missing node card (ten nodes format)")
            nodes = c.ints(k + 1, [f"n{i}" for i in range(1, 11)], width=w)
            k += 2
        else:
            v = c.ints(k, ["eid", "pid"] + [f"n{i}" for i in range(1, 9)], width=w)
            eid, pid, nodes = v[0], v[1], v[2:]
            k += 1
        nodes = [n for n in nodes[:8]]
        if all(n == 0 for n in nodes[4:8]):  # 4-node tetra in an 8-field card
            nodes = nodes[:4] + [nodes[3]] * 4
        if any(n <= 0 for n in nodes):
            raise InputError(f"{c.where(card)}: element {eid}: node ids must be positive")
        ids.append(eid + tr.off("elem"))
        pids.append(pid + tr.off("part"))
        conn.append([n + tr.off("node") for n in nodes])
        lines.append(card.line)
    _record(c, ids, conn, lines)
    _add_grouped(c.r.b.add_solids, ids, pids, conn)


def _record(c: "Ctx", ids, conn, lines) -> None:
    if ids:
        c.r.element_cards.append((c.name, np.asarray(ids), np.asarray(conn), c.path, lines))


def _add_grouped(fn, ids, pids, conn, extra=None):
    if not ids:
        return
    ids, pids = np.asarray(ids), np.asarray(pids)
    conn = np.asarray(conn)
    for pid in np.unique(pids):
        sel = pids == pid
        if extra is None:
            fn(ids[sel], int(pid), conn[sel])
        else:
            fn(ids[sel], int(pid), conn[sel], extra[sel])


def _element_shell(c: Ctx) -> None:
    tr = c.tr
    w = 10 if c.i10 else 8
    ids, pids, conn, lines = [], [], [], []
    thick = "THICKNESS" in c.name
    k = 0
    while k < len(c.cards):
        card = c.cards[k]
        if not card.text.strip():
            k += 1
            continue
        v = c.ints(k, ["eid", "pid", "n1", "n2", "n3", "n4"], width=w)
        k += 2 if thick else 1
        nodes = v[2:6]
        if nodes[3] == 0:
            nodes[3] = nodes[2]
        if any(n <= 0 for n in nodes):
            raise InputError(f"{c.where(card)}: element {v[0]}: needs at least 3 positive node ids")
        ids.append(v[0] + tr.off("elem"))
        pids.append(v[1] + tr.off("part"))
        conn.append([n + tr.off("node") for n in nodes])
        lines.append(card.line)
    _record(c, ids, conn, lines)
    _add_grouped(c.r.b.add_shells, ids, pids, conn)


def _element_beam(c: Ctx) -> None:
    tr = c.tr
    w = 10 if c.i10 else 8
    ids, pids, conn, n3s, lines = [], [], [], [], []
    for k, card in enumerate(c.cards):
        if not card.text.strip():
            continue
        v = c.ints(k, ["eid", "pid", "n1", "n2", "n3"], width=w)
        if v[2] <= 0 or v[3] <= 0:
            raise InputError(f"{c.where(card)}: element {v[0]}: needs nodes n1 and n2")
        if v[4] <= 0:
            raise InputError(f"{c.where(card)}: element {v[0]}: a third node n3 (section orientation) is required")
        ids.append(v[0] + tr.off("elem"))
        pids.append(v[1] + tr.off("part"))
        conn.append([v[2] + tr.off("node"), v[3] + tr.off("node")])
        n3s.append(v[4] + tr.off("node"))
        lines.append(card.line)
    _record(c, ids, [cn + [n3] for cn, n3 in zip(conn, n3s)], lines)
    _add_grouped(c.r.b.add_beams, ids, pids, conn, np.asarray(n3s))


def _element_discrete(c: Ctx) -> None:
    tr = c.tr
    for k, card in enumerate(c.cards):
        if card.text.strip():
            eid, pid, n1, n2, vid, sf, pf, offset = c.mixed(k, [("eid", int, 8, 0), ("pid", int, 8, 0), ("n1", int, 8, 0),
                                                                ("n2", int, 8, 0), ("vid", int, 8, 0), ("s", float, 16, 1.0),
                                                                ("pf", int, 8, 0), ("offset", float, 16, 0.0)])
            if vid:
                raise InputError(f"{c.where(card)}: field 'vid' (orientation vector) is not supported yet")
            c.r.b.add_discrete(eid + tr.off("elem"), pid + tr.off("part"), n1 + tr.off("node"), n2 + tr.off("node"),
                               scale=sf, offset=offset)


def _element_mass(c: Ctx) -> None:
    tr = c.tr
    for k, card in enumerate(c.cards):
        if card.text.strip():
            eid, nid, mass = c.mixed(k, [("eid", int, 8, 0), ("nid", int, 8, 0), ("mass", float, 16, 0.0)])
            c.r.b.add_mass(eid + tr.off("elem"), nid + tr.off("node"), mass)


def _part_card(c: Ctx, k: int) -> int:
    """The heading (card k) and PID SECID MID EOSID HGID card (k + 1) of a *PART or *PART_INERTIA:
    adds the part, returns its id (with the include's offset)."""
    tr = c.tr
    title = c.cards[k].text.strip()
    pid, secid, mid, eosid, hgid = c.ints(k + 1, ["pid", "secid", "mid", "eosid", "hgid"])
    hg = hgid + tr.off("sec") if hgid else c.r._hg_default
    c.r.part_cards[pid + tr.off("part")] = (c.path, c.cards[k + 1].line, mid + tr.off("mat"), secid + tr.off("sec"))
    _guard(c, c.cards[k + 1], c.r.b.add_part, pid + tr.off("part"), secid + tr.off("sec"), mid + tr.off("mat"), hg, title)
    return pid + tr.off("part")


def _part(c: Ctx) -> None:
    c.need(2)
    for k in range(0, len(c.cards) - 1, 2):
        _part_card(c, k)


def _part_inertia(c: Ctx) -> None:
    """*PART_INERTIA: card 1 heading, card 2 PID SECID MID EOSID HGID, card 3 XC YC ZC TM IRCS
    NODEID, card 4 IXX IXY IXZ IYY IYZ IZZ (global axes: IRCS 0; IRCS 1: in the local system of
    card 6), card 5 VTX VTY VTZ VRX VRY VRZ, card 6 (IRCS 1) XL YL ZL XLIP YLIP ZLIP CID: the local
    x axis and a vector in the local x-y plane, or the *DEFINE_COORDINATE_SYSTEM CID."""
    c.need(5)
    pid = _part_card(c, 0)
    tr = c.tr
    xc, yc, zc, tm, ircs, nodeid = c.floats(2, ["xc", "yc", "zc", "tm", "ircs", "nodeid"])
    ircs, nodeid = int(ircs), int(nodeid)
    if ircs not in (0, 1):
        raise InputError(f"{c.where(c.cards[2])}: IRCS = {ircs} must be 0 (global axes) or 1 (a local system, card 6)")
    ixx, ixy, ixz, iyy, iyz, izz = c.floats(3, ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
    v = c.floats(4, ["vtx", "vty", "vtz", "vrx", "vry", "vrz"])
    R = tr.matrix[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-9):
        raise InputError(f"{c.where(c.cards[3])}: *PART_INERTIA under a scaling *DEFINE_TRANSFORMATION is not supported")
    I_local = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    frame_vecs, cid = None, 0
    if ircs == 1:
        c.need(6)
        xl, yl, zl, xlip, ylip, zlip = c.floats(5, ["xl", "yl", "zl", "xlip", "ylip", "zlip"])
        cid = c.ints(5, ["xl", "yl", "zl", "xlip", "ylip", "zlip", "cid"])[6]
        if not cid:
            ex, ep = np.array([xl, yl, zl]), np.array([xlip, ylip, zlip])
            ez = np.cross(ex, ep)
            if np.linalg.norm(ex) == 0.0 or np.linalg.norm(ez) == 0.0:
                raise InputError(f"{c.where(c.cards[5])}: IRCS = 1: the local x axis (XL YL ZL) and the x-y plane vector "
                                 "(XLIP YLIP ZLIP) must be nonzero and not parallel")
            ex, ez = ex / np.linalg.norm(ex), ez / np.linalg.norm(ez)
            frame_vecs = np.stack([ex, np.cross(ez, ex), ez])  # rows: the local axes in the deck's axes
    center = tr.point(np.array([xc, yc, zc]))
    node = nodeid + tr.off("node") if nodeid else 0

    def apply():
        F = np.eye(3)
        if ircs == 1:
            if cid:  # a coordinate system is stored in global axes already (include transform applied)
                key = cid + tr.off("set")
                if key not in c.r.coordinate_systems:
                    raise InputError(f"{c.where(c.cards[5])}: IRCS = 1: CID {cid} is not defined (*DEFINE_COORDINATE_SYSTEM)")
                F = c.r.coordinate_systems[key] @ R  # back to the deck's axes; R rotates all below
            else:
                F = frame_vecs
        I = R @ (F.T @ I_local @ F) @ R.T  # local -> the deck's axes -> rotated with the include
        inertia = (I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2])
        _guard(c, c.cards[2], c.r.b.set_part_inertia, pid, tm, center, inertia,
               tr.vector(np.array(v[:3])), tr.vector(np.array(v[3:])), node)

    c.r._deferred.append(apply)


def _section_solid(c: Ctx) -> None:
    cards = c.data_cards()
    k0 = len(c.cards) - len(cards)
    secid, elform = c.ints(k0, ["secid", "elform"])
    _guard(c, c.cards[k0], c.r.b.add_section_solid, secid + c.tr.off("sec"), elform)


def _section_shell(c: Ctx) -> None:
    cards = c.data_cards()
    k0 = len(c.cards) - len(cards)
    c.need(k0 + 2)
    secid, elform, shrf, nip, propt, qr = c.floats(k0, ["secid", "elform", "shrf", "nip", "propt", "qr/irid"], [0, 2, 1.0, 2, 1, 0])
    t1, t2, t3, t4 = c.floats(k0 + 1, ["t1", "t2", "t3", "t4"])
    if int(qr) != 0:
        raise InputError(f"{c.where(c.cards[k0])}: QR/IRID {int(qr)} is not supported yet (0: Gauss; Lobatto via *CONTROL_SHELL INTGRD = 1)")
    rule = "gauss"
    try:
        c.r.b.add_section_shell(int(secid) + c.tr.off("sec"), t1, nip=int(nip) or 2, rule=rule, elform=int(elform),
                                shrf=shrf if shrf > 0 else 5.0 / 6.0)
    except InputError as err:
        raise InputError(f"{c.where(c.cards[k0])}: {err}") from None


def _section_beam(c: Ctx) -> None:
    cards = c.data_cards()
    k0 = len(c.cards) - len(cards)
    c.need(k0 + 2)
    secid, elform, shrf, qr, cst = c.floats(k0, ["secid", "elform", "shrf", "qr/irid", "cst"], [0, 1, 1.0, 2, 0])
    ts1, ts2, tt1, tt2 = c.floats(k0 + 1, ["ts1", "ts2", "tt1", "tt2"])
    if int(elform) != 1:
        raise InputError(f"{c.where(c.cards[k0])}: ELFORM {int(elform)} is not supported yet (1: Hughes-Liu with CST 0 or 1)")
    if qr < 0:  # a standard section of *INTEGRATION_BEAM -QR (which may come later in the deck)
        irid, card, sid = int(-qr), c.cards[k0], int(secid) + c.tr.off("sec")

        def apply():
            if irid not in c.r.integration_beam:
                raise InputError(f"{c.where(card)}: *INTEGRATION_BEAM {irid} is not defined")
            w, tf, dd, tw = c.r.integration_beam[irid]
            if abs(tf - tw) > 1e-9 * max(tf, tw):
                raise InputError(f"{c.where(card)}: *INTEGRATION_BEAM {irid}: a box with flange TF {tf} and web TW {tw} "
                                 "of different thickness is not supported yet")
            _guard(c, card, c.r.b.add_section_beam, sid, "box", (w, dd, tf), shrf=shrf if shrf > 0 else 5.0 / 6.0)
        c.r._sections_deferred.append(apply)
        return
    if int(cst) == 0:
        shape, dims = "rectangle", (ts1, tt1)
    elif int(cst) == 1:
        shape, dims = ("circle", (ts1,)) if tt1 <= 0 else ("tube", (ts1, 0.5 * (ts1 - tt1)))
    else:
        raise InputError(f"{c.where(c.cards[k0])}: CST {int(cst)} is not supported yet (0 rectangle, 1 tube)")
    try:
        c.r.b.add_section_beam(int(secid) + c.tr.off("sec"), shape, dims, shrf=shrf if shrf > 0 else 5.0 / 6.0)
    except InputError as err:
        raise InputError(f"{c.where(c.cards[k0])}: {err}") from None


def _integration_beam(c: Ctx) -> None:
    """*INTEGRATION_BEAM: IRID, NIP, RA, ICST; ICST 5 (rectangular tubing) with W, TF, D, TW."""
    cards = c.data_cards()
    k0 = len(c.cards) - len(cards)
    c.need(k0 + 2)
    irid, nip, ra, icst = c.floats(k0, ["irid", "nip", "ra", "icst"])
    if int(icst) != 5:
        raise InputError(f"{c.where(c.cards[k0])}: ICST {int(icst)} is not supported yet (5: rectangular tubing)")
    c.r.integration_beam[int(irid)] = tuple(c.floats(k0 + 1, ["w", "tf", "d", "tw"]))


def _section_discrete(c: Ctx) -> None:
    cards = c.data_cards()
    k0 = len(c.cards) - len(cards)
    c.r.b.add_section_discrete(c.ints(k0, ["secid"])[0] + c.tr.off("sec"))


def _mat(c: Ctx, k0: int):
    return c.ints(k0, ["mid"])[0] + c.tr.off("mat")


def _guard(c: Ctx, card: Card, fn, *args, **kw):
    try:
        return fn(*args, **kw)
    except InputError as err:
        raise InputError(f"{c.where(card)}: {err}") from None


def _mat_elastic(c: Ctx) -> None:
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 1)
    mid, ro, e, pr = c.floats(k0, ["mid", "ro", "e", "pr"])
    _guard(c, c.cards[k0], c.r.b.add_material_elastic, int(mid) + c.tr.off("mat"), ro, e, pr)


def _mat_null(c: Ctx) -> None:
    """*MAT_NULL (009): MID RO PC MU TEROD CEROD YM PR; for shells (PC, MU, TEROD, CEROD act on
    solids with an equation of state, which are refused)."""
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 1)
    mid, ro, _pc, _mu, _terod, _cerod, ym, pr = c.floats(k0, ["mid", "ro", "pc", "mu", "terod", "cerod", "ym", "pr"])
    _guard(c, c.cards[k0], c.r.b.add_material_null, int(mid) + c.tr.off("mat"), ro, ym, pr)


def _mat_plp(c: Ctx) -> None:
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 2)
    mid, ro, e, pr, sigy, etan, fail = c.floats(k0, ["mid", "ro", "e", "pr", "sigy", "etan", "fail"])
    cp, pp, lcss, lcsr, vp = c.floats(k0 + 1, ["c", "p", "lcss", "lcsr", "vp"])
    if vp:
        raise InputError(f"{c.where(c.cards[k0 + 1])}: VP = {vp} (viscoplastic rate) is not supported yet (VP = 0: C, P "
                         "or LCSR scale the yield stress)")
    if lcsr < 0:
        raise InputError(f"{c.where(c.cards[k0 + 1])}: LCSR = {int(lcsr)} < 0 (a viscoplastic rate curve) is not supported yet")
    lc = int(lcss) + c.tr.off("curve") if lcss else None
    lr = int(lcsr) + c.tr.off("curve") if lcsr else None
    if lc is not None and lc in c.r.b.tables and (cp or lr):
        c.r._warn(f"{c.where(c.cards[k0 + 1])}: LCSS {int(lcss)} is a *DEFINE_TABLE (yield curves per strain rate): "
                  "C, P and LCSR are ignored")
        cp, pp, lr = 0.0, 0.0, None
    if lc is None and len(c.cards) >= k0 + 4:
        eps = c.floats(k0 + 2, [f"eps{i}" for i in range(1, 9)])
        es = c.floats(k0 + 3, [f"es{i}" for i in range(1, 9)])
        n = sum(1 for v in es if v > 0)
        if n >= 2:
            lc = -int(mid) - 1_000_000
            c.r.b.add_curve(lc, eps[:n], es[:n])
    _guard(c, c.cards[k0], c.r.b.add_material_piecewise_linear_plasticity, int(mid) + c.tr.off("mat"), ro, e, pr,
           sigy, etan, fail if 0 < fail < 1e20 else 0.0, lc, cp, pp, lr)  # positional: _guard's own first argument is c


def _mat_plastic_kinematic(c: Ctx) -> None:
    k0 = len(c.cards) - len(c.data_cards())
    mid, ro, e, pr, sigy, etan, beta = c.floats(k0, ["mid", "ro", "e", "pr", "sigy", "etan", "beta"])
    src, srp, fs, vp = c.floats(k0 + 1, ["src", "srp", "fs", "vp"]) if len(c.cards) > k0 + 1 else (0.0, 0.0, 0.0, 0.0)
    if vp:
        raise InputError(f"{c.where(c.cards[k0 + 1])}: VP = {vp} (viscoplastic rate) is not supported yet (VP = 0: SRC, "
                         "SRP scale the yield stress)")
    _guard(c, c.cards[k0], c.r.b.add_material_plastic_kinematic, int(mid) + c.tr.off("mat"), ro, e, pr,
           sigy, etan, beta, src, srp, fs if 0 < fs < 1e20 else 0.0)  # positional: _guard's own first argument is c


def _mat_crushable_foam(c: Ctx) -> None:
    k0 = len(c.cards) - len(c.data_cards())
    mid, ro, e, pr, lcid, tsc, damp = c.floats(k0, ["mid", "ro", "e", "pr", "lcid", "tsc", "damp"], [0, 0, 0, 0, 0, 0, 0.1])
    _guard(c, c.cards[k0], c.r.b.add_material_crushable_foam, int(mid) + c.tr.off("mat"), ro, e, pr,
           int(lcid) + c.tr.off("curve"), tsc=tsc, damp=damp)


def _mat_spring_elastic(c: Ctx) -> None:
    k0 = len(c.cards) - len(c.data_cards())
    mid, k = c.floats(k0, ["mid", "k"])
    _guard(c, c.cards[k0], c.r.b.add_material_spring_elastic, int(mid) + c.tr.off("mat"), k)


def _mat_damper_viscous(c: Ctx) -> None:
    k0 = len(c.cards) - len(c.data_cards())
    mid, dc = c.floats(k0, ["mid", "dc"])
    _guard(c, c.cards[k0], c.r.b.add_material_damper_viscous, int(mid) + c.tr.off("mat"), dc)


def _mat_spring_nonlinear(c: Ctx) -> None:
    k0 = len(c.cards) - len(c.data_cards())
    mid, lcd = c.ints(k0, ["mid", "lcd"])
    _guard(c, c.cards[k0], c.r.b.add_material_spring_nonlinear_elastic, mid + c.tr.off("mat"), lcd + c.tr.off("curve"))


def _define_curve(c: Ctx) -> None:
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 1)
    lcid, sidr, sfa, sfo, offa, offo = c.floats(k0, ["lcid", "sidr", "sfa", "sfo", "offa", "offo"], [0, 0, 1.0, 1.0, 0, 0])
    xs, ys = [], []
    for k in range(k0 + 1, len(c.cards)):
        if c.cards[k].text.strip():
            a, o = c.floats(k, ["a", "o"], width=20)
            xs.append(a)
            ys.append(o)
    lc = _guard(c, c.cards[k0], c.r.b.add_curve, int(lcid) + c.tr.off("curve"), xs, ys, sfa=sfa or 1.0, sfo=sfo or 1.0, offa=offa, offo=offo)
    t = c.r._table
    if t is not None:
        t["ids"].append(lc)
        if len(t["ids"]) == len(t["values"]):
            c.r._table = None
            try:
                c.r.b.add_table(t["tbid"], t["values"], t["ids"], t["sfa"], t["offa"])
            except InputError as err:
                raise InputError(f"{t['where']}: {err}") from None


def _define_table(c: Ctx) -> None:
    """*DEFINE_TABLE: TBID SFA OFFA, then one VALUE per card (20 wide); the next *DEFINE_CURVE
    blocks, one per value and in order, are its curves."""
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 2)
    tbid, sfa, offa = c.floats(k0, ["tbid", "sfa", "offa"], [0, 1.0, 0.0])
    values = [c.floats(k, ["value"], width=20)[0] for k in range(k0 + 1, len(c.cards)) if c.cards[k].text.strip()]
    c.r._table = dict(tbid=int(tbid) + c.tr.off("curve"), values=values, sfa=sfa or 1.0, offa=offa, ids=[],
                      where=c.where(c.cards[k0]))


def _id_list(c: Ctx, start: int, off: int):
    ids = []
    for k in range(start, len(c.cards)):
        if c.cards[k].text.strip():
            ids.extend(v for v in c.ints(k, [f"id{i}" for i in range(1, 9)]) if v > 0)
    return [v + off for v in ids]


def _mat_rigid(c: Ctx) -> None:
    """*MAT_RIGID (020): card 1 MID RO E PR; card 2 CMO CON1 CON2 (global constraints)."""
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 1)
    mid, ro, e, pr = c.floats(k0, ["mid", "ro", "e", "pr"])
    cmo = con1 = con2 = 0
    if len(c.cards) > k0 + 1 and c.cards[k0 + 1].text.strip():
        cmo, con1, con2 = (int(v) for v in c.floats(k0 + 1, ["cmo", "con1", "con2"]))
    _guard(c, c.cards[k0], c.r.b.add_material_rigid, int(mid) + c.tr.off("mat"), ro, e or 210.0, pr or 0.3,
           cmo=cmo, con1=con1, con2=con2)


def _constrained_rigid_bodies(c: Ctx) -> None:
    """*CONSTRAINED_RIGID_BODIES: PIDM PIDS per card."""
    for k, card in enumerate(c.cards):
        if card.text.strip():
            pm, ps = c.ints(k, ["pidm", "pids"])
            c.r.b.merge_rigid_bodies(pm + c.tr.off("part"), ps + c.tr.off("part"))


def _constrained_nodal_rigid_body(c: Ctx) -> None:
    """*CONSTRAINED_NODAL_RIGID_BODY: PID CID NSID (a node set)."""
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 1)
    pid, cid, nsid = c.ints(k0, ["pid", "cid", "nsid"])
    if cid:
        raise InputError(f"{c.where(c.cards[k0])}: CID (local system) is not supported yet")
    ref = {"set": nsid + c.tr.off("set")}
    c.r._deferred.append(lambda: _guard(c, c.cards[k0], c.r.b.add_nodal_rigid_body, pid + c.tr.off("part"), ref))


def _constrained_extra_nodes(c: Ctx) -> None:
    """*CONSTRAINED_EXTRA_NODES_NODE (PID NID per card) / _SET (PID NSID)."""
    is_set = c.name.endswith("_SET")
    for k, card in enumerate(c.cards):
        if card.text.strip():
            pid, ref = c.ints(k, ["pid", "nsid" if is_set else "nid"])
            nodes = _nodes_ref(c, ref, is_set)
            c.r._deferred.append(lambda pid=pid, nodes=nodes, k=k: _guard(c, c.cards[k], c.r.b.add_extra_nodes,
                                                                          pid + c.tr.off("part"), nodes))


def _constrained_joint(c: Ctx) -> None:
    """*CONSTRAINED_JOINT_SPHERICAL / _REVOLUTE / _CYLINDRICAL / _TRANSLATIONAL: N1 .. N6 RPS DAMP (penalty; DAMP 0
    means the default 1: critically damped joint springs)."""
    kind = c.name.rsplit("_", 1)[1].lower()
    k0 = 1 if c.option == "ID" else 0
    c.need(k0 + 1)
    jid = c.ints(0, ["jid"])[0] if c.option == "ID" else len(c.r.b.joints) + 1
    v = c.floats(k0, ["n1", "n2", "n3", "n4", "n5", "n6", "rps", "damp"])
    need = {"spherical": 2, "revolute": 4, "cylindrical": 4, "translational": 6}[kind]
    nodes = [int(n) + c.tr.off("node") for n in v[:need]]
    _guard(c, c.cards[k0], c.r.b.add_joint, jid, kind, nodes, rps=v[6] or 1.0, damp=v[7] or 1.0)


def _constrained_spotweld(c: Ctx) -> None:
    """*CONSTRAINED_SPOTWELD[_ID]: N1 N2 SN SS N M TF EP."""
    k0 = 1 if c.option == "ID" else 0
    c.need(k0 + 1)
    wid = c.ints(0, ["wid"])[0] if c.option == "ID" else len(c.r.b.spotwelds) + 1
    n1, n2, sn, ss, n, m, tf, ep = c.floats(k0, ["n1", "n2", "sn", "ss", "n", "m", "tf", "ep"])
    if ep and ep < 1e20:
        c.r._warn(f"{c.where(c.cards[k0])}: spotweld EP (plastic strain failure) ignored")
    _guard(c, c.cards[k0], c.r.b.add_spotweld, wid, int(n1) + c.tr.off("node"), int(n2) + c.tr.off("node"), sn, ss,
           n or 2.0, m or 2.0, tf or 1e20)


def _define_coordinate_system(c: Ctx) -> None:
    """*DEFINE_COORDINATE_SYSTEM: CID XO YO ZO XL YL ZL (origin, a point on the local x axis), card
    2 XP YP ZP (a point in the local x-y plane). Kept as an orthonormal frame (rows x, y, z)."""
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 2)
    cid, xo, yo, zo, xl, yl, zl = c.floats(k0, ["cid", "xo", "yo", "zo", "xl", "yl", "zl"])
    xp, yp, zp = c.floats(k0 + 1, ["xp", "yp", "zp"])
    o = c.tr.point(np.array([xo, yo, zo]))
    ex = c.tr.point(np.array([xl, yl, zl])) - o
    ep = c.tr.point(np.array([xp, yp, zp])) - o
    ez = np.cross(ex, ep)
    if np.linalg.norm(ex) == 0.0 or np.linalg.norm(ez) == 0.0:
        raise InputError(f"{c.where(c.cards[k0])}: the three points of coordinate system {int(cid)} are collinear")
    ex, ez = ex / np.linalg.norm(ex), ez / np.linalg.norm(ez)
    c.r.coordinate_systems[int(cid) + c.tr.off("set")] = np.stack([ex, np.cross(ez, ex), ez])


def _joint_stiffness_generalized(c: Ctx) -> None:
    """*CONSTRAINED_JOINT_STIFFNESS_GENERALIZED about one local axis of CIDA: card 1 JSID PIDA PIDB
    CIDA CIDB JID; card 2 LCIDPH LCIDT LCIDPS DLCIDPH DLCIDT DLCIDPS (moment / damping curves: linear,
    through the origin: their slopes are k and c); card 3 ESPH FMPH EST FMT ESPS FMPS (stop
    stiffness, friction: 0); card 4 NSAPH PSAPH NSAT PSAT NSAPS PSAPS (stop angles, degrees,
    symmetric). One of phi (x), theta (y), psi (z) may be used."""
    c.need(4)
    jsid, pida, pidb, cida, cidb, jid = c.ints(0, ["jsid", "pida", "pidb", "cida", "cidb", "jid"])
    lc = c.ints(1, ["lcidph", "lcidt", "lcidps", "dlcidph", "dlcidt", "dlcidps"])
    es = c.floats(2, ["esph", "fmph", "est", "fmt", "esps", "fmps"])
    sa = c.floats(3, ["nsaph", "psaph", "nsat", "psat", "nsaps", "psaps"])
    used = [k for k in range(3) if lc[k] or lc[k + 3]]
    if len(used) != 1:
        raise InputError(f"{c.where(c.cards[1])}: exactly one of phi, theta, psi may carry curves (got {len(used)})")
    k = used[0]
    if es[2 * k + 1]:
        raise InputError(f"{c.where(c.cards[2])}: joint friction moment is not supported yet")
    neg, pos = sa[2 * k], sa[2 * k + 1]
    if neg and pos and abs(abs(neg) - abs(pos)) > 1e-9 * abs(pos):
        raise InputError(f"{c.where(c.cards[3])}: stop angles must be symmetric (NSA = -PSA)")
    stop = np.radians(max(abs(neg), abs(pos)))
    b = c.r.b

    def slope(lcid, what):
        if not lcid:
            return 0.0
        key = lcid + c.tr.off("curve")
        if key not in b.curves:
            raise InputError(f"{c.where(c.cards[1])}: {what} curve {lcid} is not defined")
        x, y = b.curves[key]
        sl = np.polyfit(x, y, 1) if len(x) > 1 else (0.0, y[0])
        if abs(sl[1]) > 1e-9 * max(abs(y).max(), 1e-30) or np.abs(np.polyval(sl, x) - y).max() > 1e-6 * max(abs(y).max(), 1e-30):
            raise InputError(f"{c.where(c.cards[1])}: {what} curve {lcid} must be linear through the origin")
        return float(sl[0])

    def apply():
        if cida + c.tr.off("set") not in c.r.coordinate_systems:
            raise InputError(f"{c.where(c.cards[0])}: coordinate system CIDA {cida} is not defined (*DEFINE_COORDINATE_SYSTEM)")
        axis = c.r.coordinate_systems[cida + c.tr.off("set")][k]
        opts = dict(k=slope(lc[k], "moment"), c=slope(lc[k + 3], "damping"), stop=stop, k_stop=es[2 * k])
        try:
            b.add_joint_stiffness(jsid, pida + c.tr.off("part"), pidb + c.tr.off("part"), axis, **opts)
        except InputError as err:
            raise InputError(f"{c.where(c.cards[0])}: {err}") from None

    c.r._deferred.append(apply)


def _set_list(c: Ctx, add, id_kind: str) -> None:
    """*SET_<kind>_LIST: SID, then ids 8 to a card (offset by the include's ``id_kind`` offset)."""
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 1)
    sid = c.ints(k0, ["sid"])[0] + c.tr.off("set")
    add(sid, _id_list(c, k0 + 1, c.tr.off(id_kind)))


def _set_shell_list(c: Ctx) -> None:
    _set_list(c, c.r.b.add_shell_set, "elem")


_SET_KINDS = {"NODE": ("add_node_set", "node_sets", "node"), "PART": ("add_part_set", "part_sets", "part"),
              "SHELL": ("add_shell_set", "shell_sets", "elem")}


def _set_generate(c: Ctx) -> None:
    """*SET_NODE / PART / SHELL_LIST_GENERATE: SID, then ranges B1BEG B1END ... (4 to a card),
    every id from each BEG to its END."""
    add, _, id_kind = _SET_KINDS[c.name.split("_")[1]]
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 1)
    sid = c.ints(k0, ["sid"])[0] + c.tr.off("set")
    ids = []
    for k in range(k0 + 1, len(c.cards)):
        if not c.cards[k].text.strip():
            continue
        v = c.ints(k, [f"b{i // 2 + 1}{'beg' if i % 2 == 0 else 'end'}" for i in range(8)])
        for beg, end in zip(v[0::2], v[1::2]):
            if beg == 0 and end == 0:
                continue
            if beg <= 0 or end < beg:
                raise InputError(f"{c.where(c.cards[k])}: range {beg}..{end} of set {sid} is not increasing and positive")
            if end - beg > 50_000_000:
                raise InputError(f"{c.where(c.cards[k])}: range {beg}..{end} of set {sid} is too long")
            ids.extend(range(beg, end + 1))
    getattr(c.r.b, add)(sid, [v + c.tr.off(id_kind) for v in ids])


def _set_add(c: Ctx) -> None:
    """*SET_NODE / PART / SHELL_ADD: SID, then the ids of sets (8 to a card) whose union it is;
    the sets must be defined before it."""
    add, store, _ = _SET_KINDS[c.name.split("_")[1]]
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 1)
    sid = c.ints(k0, ["sid"])[0] + c.tr.off("set")
    members = []
    sets = getattr(c.r.b, store)
    for s in _id_list(c, k0 + 1, c.tr.off("set")):
        if s not in sets:
            raise InputError(f"{c.where(c.cards[k0])}: *SET_{c.name.split('_')[1]}_ADD {sid}: set {s} is not defined (before it)")
        members.extend(int(v) for v in sets[s])
    getattr(c.r.b, add)(sid, list(dict.fromkeys(members)))


def _load_shell(c: Ctx) -> None:
    """*LOAD_SHELL_SET (SSID LCID SF AT) / *LOAD_SHELL_ELEMENT (EID LCID SF AT), per card."""
    is_set = c.name.endswith("_SET")
    for k, card in enumerate(c.cards):
        if not card.text.strip():
            continue
        ref, lcid = c.ints(k, ["ssid" if is_set else "eid", "lcid"])
        sf, at = c.floats(k, ["ssid", "lcid", "sf", "at"])[2:]
        if at:
            raise InputError(f"{c.where(card)}: field 'at' (arrival time) is not supported yet")
        shells = {"set": ref + c.tr.off("set")} if is_set else [ref + c.tr.off("elem")]
        lc = lcid + c.tr.off("curve") if lcid else None
        c.r._deferred.append(lambda shells=shells, lc=lc, sf=sf or 1.0, card=card: _guard(
            c, card, c.r.b.add_shell_pressure, shells=shells, lcid=lc, scale=sf))


def _segment_nodes(c: Ctx, card: Card, n) -> list[int]:
    """A segment card's N1..N4 as node ids (include offset added): a blank N4 repeats N3 (a triangle)."""
    n = list(n)
    n[3] = n[3] or n[2]
    if min(n) <= 0:
        raise InputError(f"{c.where(card)}: a segment needs nodes N1, N2, N3 > 0")
    return [v + c.tr.off("node") for v in n]


def _set_segment(c: Ctx) -> None:
    """*SET_SEGMENT: SID (DA1..DA4, SOLVER: not used), then a segment per card: N1 N2 N3 N4 (A1..A4:
    not used); a triangle repeats N3 or leaves N4 blank."""
    k0 = len(c.cards) - len(c.data_cards())
    c.need(k0 + 1)
    sid = c.ints(k0, ["sid"])[0]
    segs = [_segment_nodes(c, c.cards[k], c.ints(k, ["n1", "n2", "n3", "n4"]))
            for k in range(k0 + 1, len(c.cards)) if c.cards[k].text.strip()]
    _guard(c, c.cards[k0], c.r.b.add_segment_set, sid + c.tr.off("set"), segs)


def _load_segment(c: Ctx) -> None:
    """*LOAD_SEGMENT_SET (SSID LCID SF AT, per card) / *LOAD_SEGMENT (LCID SF AT N1 N2 N3 N4, per
    card; a triangle repeats N3 or leaves N4 blank)."""
    is_set = c.name.endswith("_SET")
    for k, card in enumerate(c.data_cards(), start=len(c.cards) - len(c.data_cards())):
        if not card.text.strip():
            continue
        if is_set:
            ref, lcid = c.ints(k, ["ssid", "lcid"])
            sf, at = c.floats(k, ["ssid", "lcid", "sf", "at"])[2:]
            segs = {"set": ref + c.tr.off("set")}
        else:
            lcid, sf, at, *n = c.mixed(k, [("lcid", int, 10, 0), ("sf", float, 10, 0.0), ("at", float, 10, 0.0)]
                                       + [(f"n{i}", int, 10, 0) for i in range(1, 5)])
            segs = [_segment_nodes(c, card, n)]
        if at:
            raise InputError(f"{c.where(card)}: field 'at' (arrival time) is not supported yet")
        lc = lcid + c.tr.off("curve") if lcid else None
        c.r._deferred.append(lambda segs=segs, lc=lc, sf=sf or 1.0, card=card: _guard(
            c, card, c.r.b.add_segment_pressure, segs, lcid=lc, scale=sf))


def _set_node_list(c: Ctx) -> None:
    _set_list(c, c.r.b.add_node_set, "node")


def _set_part_list(c: Ctx) -> None:
    _set_list(c, c.r.b.add_part_set, "part")


def _nodes_ref(c: Ctx, idval: int, is_set: bool):
    if is_set:
        return {"set": idval + c.tr.off("set")}
    return [idval + c.tr.off("node")]


def _boundary_spc(c: Ctx) -> None:
    is_set = c.name.endswith("_SET")
    k0 = 1 if c.option == "ID" else 0
    for k in range(k0, len(c.cards)):
        if not c.cards[k].text.strip():
            continue
        v = c.ints(k, ["id", "cid", "dofx", "dofy", "dofz", "dofrx", "dofry", "dofrz"])
        ref = _nodes_ref(c, v[0], is_set)

        def apply(ref=ref, v=v, card=c.cards[k]):
            frame = None
            if v[1]:  # CID: the dofs are along the axes of that *DEFINE_COORDINATE_SYSTEM
                key = v[1] + c.tr.off("set")
                if key not in c.r.coordinate_systems:
                    raise InputError(f"{c.where(card)}: CID {v[1]}: *DEFINE_COORDINATE_SYSTEM {v[1]} is not defined")
                frame = c.r.coordinate_systems[key]
            _guard(c, card, c.r.b.add_spc, ref, *[bool(d) for d in v[2:8]], frame=frame)

        c.r._deferred.append(apply)


def _prescribed_motion(c: Ctx) -> None:
    """*BOUNDARY_PRESCRIBED_MOTION_NODE / _SET / _RIGID (VAD 0 velocity, 1 acceleration, 2
    displacement; rigid: DOF 1-3, 5-7)."""
    is_rigid = c.name.endswith("_RIGID")
    is_set = c.name.endswith("_SET")
    k0 = 1 if c.option == "ID" else 0
    for k in range(k0, len(c.cards)):
        if not c.cards[k].text.strip():
            continue
        nid, dof, vad, lcid = c.ints(k, ["id", "dof", "vad", "lcid"])
        sf = c.floats(k, ["id", "dof", "vad", "lcid", "sf"], [0, 0, 0, 0, 1.0])[4]
        if vad not in (0, 1, 2):
            raise InputError(f"{c.where(c.cards[k])}: VAD {vad} is not supported yet (0 velocity, 1 acceleration, 2 displacement)")
        if is_rigid:
            c.r._deferred.append(lambda pid=nid + c.tr.off("part"), dof=dof, lc=lcid + c.tr.off("curve"), sf=sf, k=k, vad=vad: _guard(
                c, c.cards[k], c.r.b.add_prescribed_rigid_velocity, pid, dof, lc, sf, vad))
            continue
        if dof not in (1, 2, 3):
            raise InputError(f"{c.where(c.cards[k])}: DOF {dof} is not supported yet (1, 2, 3)")
        ref = _nodes_ref(c, nid, is_set)
        lc = lcid + c.tr.off("curve")
        c.r._deferred.append(lambda ref=ref, dof=dof, vad=vad, lc=lc, sf=sf: c.r.b.add_prescribed_motion(ref, dof, vad, lc, sf))


def _initial_velocity(c: Ctx) -> None:
    c.need(2)
    nsid = c.ints(0, ["nsid"])[0]
    vx, vy, vz, wx, wy, wz = c.floats(1, ["vx", "vy", "vz", "vxr", "vyr", "vzr"])
    if wx or wy or wz:  # was read past without a word: refused, as in *INITIAL_VELOCITY_NODE
        raise InputError(f"{c.where(c.cards[1])}: rotational velocities VXR, VYR, VZR are not supported yet")
    ref = "all" if nsid == 0 else {"set": nsid + c.tr.off("set")}
    vel = c.tr.vector(np.array([vx, vy, vz]))
    c.r._deferred.append(lambda: c.r.b.set_initial_velocity(ref, vel))


def _initial_velocity_node(c: Ctx) -> None:
    """*INITIAL_VELOCITY_NODE: per card NID VX VY VZ VXR VYR VZR (the rotational velocities of
    shell and beam nodes [rad/ms]; other nodes have no rotational dofs)."""
    by_velocity: dict[tuple, list] = {}  # nodes of one velocity in one call
    for k, card in enumerate(c.cards):
        if not card.text.strip():
            continue
        nid = c.ints(k, ["nid"])[0]
        vals = tuple(c.floats(k, ["nid", "vx", "vy", "vz", "vxr", "vyr", "vzr"])[1:])
        by_velocity.setdefault(vals, []).append(nid + c.tr.off("node"))
    for v, nids in by_velocity.items():
        vel = c.tr.vector(np.array(v[:3]))
        w = c.tr.vector(np.array(v[3:])) if any(v[3:]) else None
        c.r._deferred.append(lambda n=nids, vel=vel, w=w: c.r.b.set_initial_velocity(n, vel, node_omega=w))


def _initial_velocity_generation(c: Ctx) -> None:
    c.need(2)
    vid, styp = c.ints(0, ["id", "styp"])
    omega, vx, vy, vz = c.floats(0, ["id", "styp", "omega", "vx", "vy", "vz"])[2:6]
    xc, yc, zc, nx, ny, nz = c.floats(1, ["xc", "yc", "zc", "nx", "ny", "nz"])
    axis = np.array([nx, ny, nz])
    om = None
    if omega:
        if np.linalg.norm(axis) == 0.0:
            raise InputError(f"{c.where(c.cards[1])}: rotation axis NX, NY, NZ has zero length")
        om = c.tr.vector(axis / np.linalg.norm(axis) * omega)
    center = c.tr.point(np.array([xc, yc, zc]))
    vel = c.tr.vector(np.array([vx, vy, vz]))

    def apply():
        b = c.r.b
        if styp == 3:
            ref = {"set": vid + c.tr.off("set")}
        elif styp in (1, 2):
            pids = [vid + c.tr.off("part")] if styp == 2 else list(b.part_sets.get(vid + c.tr.off("set"), []))
            if styp == 1 and vid + c.tr.off("set") not in b.part_sets:
                raise InputError(f"{c.where(c.cards[0])}: part set {vid} is not defined")
            ref = _part_nodes(b, pids)
        else:
            raise InputError(f"{c.where(c.cards[0])}: STYP {styp} unknown (1 part set, 2 part, 3 node set)")
        b.set_initial_velocity(ref, vel, omega=om, center=center)

    c.r._deferred.append(apply)


def _part_nodes(b: ModelBuilder, pids) -> np.ndarray:
    nodes = []
    pset = set(int(p) for p in pids)
    for ids, part, conn in ((b._hex_ids, b._hex_part, b._hex_conn), (b._sh_ids, b._sh_part, b._sh_conn)):
        for p, cn in zip(part, conn):
            sel = np.isin(p, list(pset))
            nodes.append(cn[sel].reshape(-1))
    for p, cn in zip(b._bm_part, b._bm_conn):
        nodes.append(cn[np.isin(p, list(pset))].reshape(-1))
    return np.unique(np.concatenate(nodes)) if nodes else np.zeros(0, np.int64)


def _load_body(c: Ctx) -> None:
    c.need(1)
    axis = "XYZ".index(c.name[-1])
    lcid = c.ints(0, ["lcid"])[0]
    sf = c.floats(0, ["lcid", "sf"], [0, 1.0])[1]
    c.r._gravity[axis] = (lcid + c.tr.off("curve") if lcid else None, sf)


def _load_cards(c: Ctx, what: str):
    """The cards of *LOAD_NODE / *LOAD_RIGID_BODY: (card, id, DOF, LCID, SF), CID 0 (global) only."""
    for k, card in enumerate(c.cards):
        if not card.text.strip():
            continue
        ident, dof, lcid = c.ints(k, [what, "dof", "lcid"])
        sf, cid = c.floats(k, [what, "dof", "lcid", "sf", "cid"], [0, 0, 0, 1.0, 0])[3:5]
        if cid:
            raise InputError(f"{c.where(card)}: CID (local system) is not supported yet")
        yield card, ident, dof, lcid, sf


def _load_node(c: Ctx) -> None:
    is_set = c.name.endswith("_SET")
    for card, nid, dof, lcid, sf in _load_cards(c, "nid"):
        ref = _nodes_ref(c, nid, is_set)
        c.r._deferred.append(lambda ref=ref, dof=dof, lc=lcid + c.tr.off("curve"), sf=sf: c.r.b.add_nodal_load(ref, dof, lc, sf))


def _load_rigid_body(c: Ctx) -> None:
    """*LOAD_RIGID_BODY: per card PID DOF LCID SF CID (DOF 1-3 force, 4-6 moment, global: CID 0)."""
    for card, pid, dof, lcid, sf in _load_cards(c, "pid"):
        if dof not in (1, 2, 3, 4, 5, 6):
            raise InputError(f"{c.where(card)}: DOF {dof} is not supported (1-3 force, 4-6 moment)")
        vec = np.zeros(3)
        vec[(dof - 1) % 3] = 1.0
        g = c.tr.vector(vec)  # a transformed include turns the load's direction
        if np.count_nonzero(np.abs(g) > 1e-12) != 1:
            raise InputError(f"{c.where(card)}: a rotated *INCLUDE turns DOF {dof} off a global axis (not supported)")
        a = int(np.argmax(np.abs(g)))
        pid_t, lc = pid + c.tr.off("part"), lcid + c.tr.off("curve")
        c.r._deferred.append(lambda pid=pid_t, dof=a + 1 + (3 if dof > 3 else 0), lc=lc, sf=sf * float(np.sign(g[a])), card=card: _guard(
            c, card, c.r.b.add_rigid_body_load, pid, dof, lc, sf))


def _rigidwall_planar(c: Ctx) -> None:
    """*RIGIDWALL_PLANAR[_FINITE][_MOVING][_FORCES]: card 1 NSID, card 2 tail, head, FRIC; _FINITE:
    XHEV, YHEV, ZHEV (head of the edge vector l from the tail), LENL, LENM; _MOVING: MASS, V0 (along
    the normal); _FORCES' card is read past (wall forces are always written to rwforc)."""
    k0 = 1 if c.option == "ID" else 0
    c.need(k0 + 2)
    wid = c.ints(0, ["id"])[0] if c.option == "ID" else None
    nsid, nsidex, boxid = c.ints(k0, ["nsid", "nsidex", "boxid"])
    if nsidex or boxid:
        raise InputError(f"{c.where(c.cards[k0])}: NSIDEX / BOXID are not supported yet")
    xt, yt, zt, xh, yh, zh, fric = c.floats(k0 + 1, ["xt", "yt", "zt", "xh", "yh", "zh", "fric"])
    edge = size = None
    k = k0 + 2
    if "FINITE" in c.name:
        c.need(k + 1)
        xe, ye, ze, lenl, lenm = c.floats(k, ["xhev", "yhev", "zhev", "lenl", "lenm"])
        if lenl <= 0.0 or lenm <= 0.0:
            raise InputError(f"{c.where(c.cards[k])}: fields 'lenl' and 'lenm' must be > 0 for a finite wall")
        edge, size = c.tr.vector(np.array([xe - xt, ye - yt, ze - zt])), (lenl, lenm)
        k += 1
    mass = v0 = 0.0
    if "MOVING" in c.name:
        c.need(k + 1)
        mass, v0 = c.floats(k, ["mass", "v0"])
        if mass <= 0.0:
            raise InputError(f"{c.where(c.cards[k])}: field 'mass' must be > 0 for a moving wall")
    tail = c.tr.point(np.array([xt, yt, zt]))
    normal = c.tr.vector(np.array([xh - xt, yh - yt, zh - zt]))
    wid = _wall_id(c, wid)
    ref = "all" if nsid == 0 else {"set": nsid + c.tr.off("set")}

    def apply():
        _guard(c, c.cards[k0], c.r.b.add_rigid_wall, wid, tail, normal, nodes=ref, friction=fric, mass=mass, velocity=v0,
               edge=edge, size=size)

    c.r._deferred.append(apply)


def _wall_id(c: Ctx, wid):
    if wid is None:  # numbered in deck order
        c.r.wall_count += 1
        wid = c.r.wall_count
    return wid


def _rigidwall_geometric(c: Ctx) -> None:
    """*RIGIDWALL_GEOMETRIC_CYLINDER (card 3: RADCYL, LENCYL; 0 = long) and _PRISM (card 3: XHEV..ZHEV
    edge vector l, LENL, LENM, LENP: base face at the tail spanned by l and m = n x l, depth LENP
    against the normal n = head - tail)."""
    k0 = 1 if c.option == "ID" else 0
    c.need(k0 + 3)
    if "MOTION" in c.name:
        raise InputError(f"{c.where(c.cards[0])}: moving geometric walls (_MOTION) are not supported yet")
    wid = c.ints(0, ["id"])[0] if c.option == "ID" else None
    nsid, nsidex, boxid = c.ints(k0, ["nsid", "nsidex", "boxid"])
    if nsidex or boxid:
        raise InputError(f"{c.where(c.cards[k0])}: NSIDEX / BOXID are not supported yet")
    xt, yt, zt, xh, yh, zh, fric = c.floats(k0 + 1, ["xt", "yt", "zt", "xh", "yh", "zh", "fric"])
    tail = c.tr.point(np.array([xt, yt, zt]))
    n = c.tr.vector(np.array([xh - xt, yh - yt, zh - zt]))
    wid = _wall_id(c, wid)
    ref = "all" if nsid == 0 else {"set": nsid + c.tr.off("set")}
    b = c.r.b
    if c.name.endswith("CYLINDER"):
        radius, length = c.floats(k0 + 2, ["radcyl", "lencyl"])
        length = length if length > 0.0 else 1.0e9

        def apply():
            _guard(c, c.cards[k0 + 2], b.add_rigid_wall_cylinder, wid, tail, n, radius, length, nodes=ref, friction=fric)
    else:
        xe, ye, ze, lenl, lenm, lenp = c.floats(k0 + 2, ["xhev", "yhev", "zhev", "lenl", "lenm", "lenp"])
        ledge = c.tr.vector(np.array([xe, ye, ze]))
        nn = np.linalg.norm(n)
        if nn == 0.0 or np.linalg.norm(ledge) == 0.0 or min(lenl, lenm, lenp) <= 0.0:
            raise InputError(f"{c.where(c.cards[k0 + 2])}: PRISM needs a normal, an edge vector and LENL, LENM, LENP > 0")
        nu = n / nn
        lu = ledge - np.dot(ledge, nu) * nu
        mu_ = np.cross(nu, lu / np.linalg.norm(lu))
        profile = [(0.0, -lenp), (lenm, -lenp), (lenm, 0.0), (0.0, 0.0)]  # (along m, along n)

        def apply():
            _guard(c, c.cards[k0 + 2], b.add_rigid_wall_prism, wid, tail, lu, mu_, profile, lenl, nodes=ref,
                   friction=fric)
    c.r._deferred.append(apply)


def _control_contact(c: Ctx) -> None:
    """*CONTROL_CONTACT card 1 SLSFAC: the SOFT = 0 penalty scale of every contact (default 0.1), RWPNAL:
    > 0 the rigid-body nodes meet the rigid walls by a penalty (0: they pass them, LS-DYNA's default);
    card 2 NSBCS: cycles of motion the broad phase's margin covers (default 10; it runs again
    when the measured motion uses the margin up), SSTHK: 0 caps a single
    surface's shell contact thickness at 0.4 x the shortest edge."""
    if c.cards:
        slsfac, rwpnal = c.floats(0, ["slsfac", "rwpnal"])
        if slsfac:
            c.r.control_contact["slsfac"] = slsfac
        if rwpnal < 0.0:
            raise InputError(f"{c.where(c.cards[0])}: RWPNAL = {rwpnal} < 0 (every node by penalty) is not supported "
                             "(0: rigid-body nodes pass the rigid walls, > 0: they meet them by a penalty)")
        c.r.b.controls.rwpnal = rwpnal
    if len(c.cards) > 1:  # card 2: USRSTR USRFRC NSBCS INTERM XPENE SSTHK
        row = c.mixed(1, [("usrstr", int, 10, 0), ("usrfrc", int, 10, 0), ("nsbcs", int, 10, 0), ("interm", int, 10, 0),
                          ("xpene", float, 10, 4.0), ("ssthk", int, 10, 0)])
        nsbcs, ssthk = row[2], row[5]
        c.r.control_contact["ssthk"] = ssthk
        if nsbcs < 0:
            raise InputError(f"*CONTROL_CONTACT: NSBCS = {nsbcs} must be >= 0 (cycles between contact sorts; 0: default 10)")
        if nsbcs > 0:
            c.r.b.controls.contact_rebuild_cycles = nsbcs


def _control_shell(c: Ctx) -> None:
    """ISTUPD (card 1, field 4) and INTGRD (card 2, field 2: 1 = Lobatto) for every shell section."""
    if c.cards:
        istupd = c.ints(0, ["wrpang", "esort", "irnxx", "istupd"])[3]
        c.r.control_shell["istupd"] = istupd
    if len(c.cards) > 1:
        c.r.control_shell["intgrd"] = c.floats(1, ["rotascl", "intgrd"])[1]


def _contact(c: Ctx) -> None:
    """*CONTACT_AUTOMATIC_SINGLE_SURFACE / _NODES_TO_SURFACE / _SURFACE_TO_SURFACE: card 1 SSID MSID
    SSTYP MSTYP (node set 4 for nodes to surface; part set 2 or part 3; segment set 0 for the
    master side, and the slave side of surface to surface), card 2 FS
    FD DC VC VDC, card 3 SFS SFM, optional card A SOFT SOFSCL (LS-DYNA's default SOFT is 0), card B
    (skipped), card C IGAP IGNORE."""
    k0 = 1 if c.option == "ID" else 0
    c.need(k0 + 2)
    cid = c.ints(0, ["cid"])[0] if c.option == "ID" else len(c.r.b.contacts) + 1
    ssid, msid, sstyp, mstyp = c.ints(k0, ["ssid", "msid", "sstyp", "mstyp"])
    fs, fd, dc, vc, vdc = c.floats(k0 + 1, ["fs", "fd", "dc", "vc", "vdc"])
    if vc < 0.0:
        raise InputError(f"{c.where(c.cards[k0 + 1])}: field 'vc' (viscous friction limit) must be >= 0")
    sfs, sfm = 1.0, 1.0
    if len(c.cards) > k0 + 2 and c.cards[k0 + 2].text.strip():
        sfs, sfm = c.floats(k0 + 2, ["sfs", "sfm"], [1.0, 1.0])
        sfs, sfm = sfs or 1.0, sfm or 1.0
    soft, sofscl = 0, 0.1
    if len(c.cards) > k0 + 3 and c.cards[k0 + 3].text.strip():
        soft_in, sofscl_in = c.floats(k0 + 3, ["soft", "sofscl"], [0, 0.1])
        soft, sofscl = int(soft_in), sofscl_in or 0.1
    if soft == 2:
        raise InputError(f"{c.where(c.cards[k0 + 3])}: SOFT = 2 (segment based) is not supported yet (0 or 1)")
    ignore = 0
    if len(c.cards) > k0 + 5 and c.cards[k0 + 5].text.strip():  # optional card B is skipped, C: IGRAP IGNORE
        ignore = c.ints(k0 + 5, ["igap", "ignore"], [0, 0])[1]
        if ignore not in (0, 1):
            raise InputError(f"{c.where(c.cards[k0 + 5])}: IGNORE = {ignore} is not supported (0 or 1)")
    opts = dict(friction=fs, fd=fd, dc=dc, vc=vc, vdc=vdc, soft=soft, sofscl=sofscl, sfs=sfs, sfm=sfm, ignore=ignore)
    tr, b = c.tr, c.r.b
    card = c.cards[k0]

    def segments_of(sid, what):
        key = sid + tr.off("set")
        if key not in b.segment_sets:
            raise InputError(f"{c.where(card)}: {what} segment set {sid} is not defined (*SET_SEGMENT)")
        return {"set": key}

    def parts_of(sid, styp, what):
        if styp == 3:
            return [sid + tr.off("part")]
        if styp == 2:
            if sid == 0:
                return None
            key = sid + tr.off("set")
            if key not in b.part_sets:
                raise InputError(f"{c.where(card)}: {what} part set {sid} is not defined")
            return [int(p) for p in b.part_sets[key]]
        raise InputError(f"{c.where(card)}: {what} type {styp} is not supported yet (0 segment set, 2 part set, 3 part)")

    def master_side():  # MSTYP 0 a segment set, 2 / 3 a part set / part
        if mstyp == 0:
            return dict(master_segments=segments_of(msid, "MSID"))
        return dict(master_parts=parts_of(msid, mstyp, "MSID"))

    def apply():
        opts["slsfac"] = c.r.control_contact.get("slsfac", 0.1)  # *CONTROL_CONTACT may come later
        opts["ssthk"] = c.r.control_contact.get("ssthk", 0)
        if c.name.endswith("SINGLE_SURFACE"):
            parts = list(b.parts) if ssid == 0 else parts_of(ssid, sstyp if sstyp else 2, "SSID")
            if not parts:
                raise InputError(f"{c.where(card)}: SSID 0 (all parts) but the deck defines no parts")
            _guard(c, card, b.add_contact, cid, "single_surface", parts=parts, **opts)
        elif c.name.endswith("SURFACE_TO_SURFACE"):
            if not ssid or not msid:
                raise InputError(f"{c.where(card)}: surface to surface needs SSID and MSID (segment set, part or part "
                                 "set: SSTYP / MSTYP 0, 2 or 3; 0 for all is not supported)")
            slave = dict(slave_segments=segments_of(ssid, "SSID")) if sstyp == 0 else dict(parts=parts_of(ssid, sstyp, "SSID"))
            _guard(c, card, b.add_contact, cid, "surface_to_surface", **slave, **master_side(), **opts)
        else:
            master = master_side() if msid else dict(master_parts=list(b.parts))
            if sstyp == 4:
                _guard(c, card, b.add_contact, cid, "nodes_to_surface", slave_nodes={"set": ssid + tr.off("set")},
                       **master, **opts)
            elif sstyp in (2, 3) and ssid:  # the nodes of a part or part set
                _guard(c, card, b.add_contact, cid, "nodes_to_surface", parts=parts_of(ssid, sstyp, "SSID"),
                       **master, **opts)
            else:
                raise InputError(f"{c.where(card)}: SSTYP {sstyp} is not supported yet (4 node set, 2 part set, 3 part)")

    c.r._deferred.append(apply)


def _contact_tied(c: Ctx) -> None:
    """*CONTACT_TIED_NODES_TO_SURFACE / _SHELL_EDGE_TO_SURFACE (rotations tied too): card 1 SSID MSID SSTYP MSTYP (slave node set SSTYP 4;
    master segment set 0, part set 2 or part 3); card 2 (friction) has no effect on a tie, card 3
    SST (or MST) < 0 sets the tie's reach |SST| [mm]. The constraint form: slave nodes are moved onto the master surface and
    follow it (builder.add_tied_nodes_to_surface). With _OFFSET (either kind): the penalty form,
    slave nodes keep their offsets, translations only; card 3's SFS scales its spring.
    _SHELL_EDGE_TO_SURFACE_BEAM_OFFSET: the penalty form with the rotations held and the offset's
    moment carried. _CONSTRAINED_OFFSET (either kind): the constraint form keeping the gap."""
    k0 = 1 if c.option == "ID" else 0
    c.need(k0 + 1)
    cid = c.ints(0, ["cid"])[0] if c.option == "ID" else len(c.r.b.contacts) + len(c.r.b.ties) + 1
    ssid, msid, sstyp, mstyp = c.ints(k0, ["ssid", "msid", "sstyp", "mstyp"])
    card = c.cards[k0]
    tr, b = c.tr, c.r.b
    constrained = c.name.endswith("_CONSTRAINED_OFFSET")
    offset = c.name.endswith("_OFFSET") and not constrained
    beam = c.name.endswith("_BEAM_OFFSET")
    sfs, tol = 1.0, 0.0
    if len(c.cards) > k0 + 2 and c.cards[k0 + 2].text.strip():
        sfs, _, sst, mst = c.floats(k0 + 2, ["sfs", "sfm", "sst", "mst"], [1.0, 1.0, 0.0, 0.0])
        sfs = sfs or 1.0
        tol = -sst if sst < 0.0 else (-mst if mst < 0.0 else 0.0)  # LS-DYNA: a negative SST (MST) is the tie's reach
    if sstyp not in (2, 3, 4) or not ssid:
        raise InputError(f"{c.where(card)}: SSID {ssid} SSTYP {sstyp}: a node set (4), part set (2) or part (3) is needed")
    if mstyp not in (0, 2, 3) or not msid:
        raise InputError(f"{c.where(card)}: MSID {msid} MSTYP {mstyp}: a segment set (0), part set (2) or part (3) is needed")

    def apply():
        master = {}
        if mstyp == 0:
            if msid + tr.off("set") not in b.segment_sets:
                raise InputError(f"{c.where(card)}: MSID segment set {msid} is not defined (*SET_SEGMENT)")
            master = dict(master_segments={"set": msid + tr.off("set")})
        elif mstyp == 3:
            master = dict(master_parts=[msid + tr.off("part")])
        else:
            if msid + tr.off("set") not in b.part_sets:
                raise InputError(f"{c.where(card)}: MSID part set {msid} is not defined")
            master = dict(master_parts=[int(p) for p in b.part_sets[msid + tr.off("set")]])
        if sstyp == 4:
            slave = {"set": ssid + tr.off("set")}
        elif sstyp == 3:
            slave = {"parts": [ssid + tr.off("part")]}
        else:
            if ssid + tr.off("set") not in b.part_sets:
                raise InputError(f"{c.where(card)}: SSID part set {ssid} is not defined")
            slave = {"parts": [int(p) for p in b.part_sets[ssid + tr.off("set")]]}
        edge = c.name.startswith("CONTACT_TIED_SHELL_EDGE")
        _guard(c, card, b.add_tied_nodes_to_surface, cid, slave, **master, tolerance=tol, rotations=edge and not offset,
               offset=offset, sfs=sfs, shell_edge=edge, moments=beam, constrained_offset=constrained)

    c.r._deferred.append(apply)


def _control_termination(c: Ctx) -> None:
    """*CONTROL_TERMINATION: ENDTIM ENDCYC DTMIN (ENDENG, ENDMAS: not supported, a warning)."""
    if c.cards:
        endtim, endcyc, dtmin, endeng, endmas = c.floats(0, ["endtim", "endcyc", "dtmin", "endeng", "endmas"])
        ctl = c.r.b.controls
        ctl.end_time = endtim
        if endcyc < 0 or dtmin < 0:
            raise InputError(f"{c.where(c.cards[0])}: ENDCYC and DTMIN must be >= 0")
        ctl.end_cycles, ctl.dt_min_factor = int(endcyc), float(dtmin)
        if endeng or endmas:
            c.r._warn(f"{c.where(c.cards[0])}: ENDENG / ENDMAS (energy / mass change termination) are not supported: "
                      "ignored (the run stops on an energy ratio above Controls.energy_ratio_limit)")


def _control_timestep(c: Ctx) -> None:
    if c.cards:
        dtinit, tssfac, isdo, tslimt, dt2ms, lctm = c.floats(0, ["dtinit", "tssfac", "isdo", "tslimt", "dt2ms", "lctm"])
        ctl = c.r.b.controls
        if tssfac > 0:
            ctl.tssfac = tssfac
        if dt2ms:
            # DT2MS < 0: mass added to elements whose step is below |DT2MS|; DT2MS > 0: every
            # element's step brought to DT2MS (mass also taken away)
            ctl.dt2ms, ctl.dt2ms_uniform = abs(dt2ms), dt2ms > 0.0
        if lctm:
            ctl.dt_max_curve = int(lctm) + c.tr.off("curve")


def _control_hourglass(c: Ctx) -> None:
    if c.cards:
        ihq = c.ints(0, ["ihq"])[0] or 1
        qh = c.floats(0, ["ihq", "qh"], [0, 0.1])[1] or 0.1
        hid = -999_999
        c.r.b.add_hourglass(hid, ihq, qh)
        c.r._hg_default = hid


def _control_bulk_viscosity(c: Ctx) -> None:
    if c.cards:
        q1, q2 = c.floats(0, ["q1", "q2"], [1.5, 0.06])
        c.r.b.controls.bulk_q1, c.r.b.controls.bulk_q2 = q1, q2


def _hourglass(c: Ctx) -> None:
    k0 = len(c.cards) - len(c.data_cards())
    hgid, ihq = c.ints(k0, ["hgid", "ihq"])
    qm = c.floats(k0, ["hgid", "ihq", "qm"], [0, 0, 0.1])[2]
    _guard(c, c.cards[k0], c.r.b.add_hourglass, hgid + c.tr.off("sec"), ihq or 1, qm)


def _damping_part_stiffness(c: Ctx) -> None:
    """*DAMPING_PART_STIFFNESS(_SET): PID (PSID), COEF read as the Rayleigh stiffness coefficient
    beta [time], as OpenRadioss reads this keyword (shell parts)."""
    for k in range(len(c.cards)):
        vid, coef = c.floats(k, ["pid", "coef"])
        if coef < 0.0:
            raise InputError(f"{c.where(c.cards[k])}: COEF = {coef} < 0 (damping by frequency) is not supported")
        if c.name.endswith("_SET"):
            sid = int(vid) + c.tr.off("set")
            card = c.cards[k]

            def apply(sid=sid, coef=coef, card=card):
                if sid not in c.r.b.part_sets:
                    raise InputError(f"{c.where(card)}: part set {sid} is not defined")
                for pid in c.r.b.part_sets[sid]:
                    c.r.b.add_damping_part_stiffness(int(pid), coef)
            c.r._deferred.append(apply)
        else:
            _guard(c, c.cards[k], c.r.b.add_damping_part_stiffness, int(vid) + c.tr.off("part"), coef)


def _damping_global(c: Ctx) -> None:
    if c.cards:
        lcid, valdmp = c.floats(0, ["lcid", "valdmp"])
        if lcid:
            raise InputError(f"{c.where(c.cards[0])}: damping curve LCID not supported yet")
        c.r.b.controls.mass_damping = valdmp


def _database_ascii(c: Ctx) -> None:
    if c.cards:
        dt = c.floats(0, ["dt"])[0]
        ctl = c.r.b.controls
        if dt > 0:
            ctl.glstat_dt = dt if ctl.glstat_dt <= 0 else min(ctl.glstat_dt, dt)


def _history_node(c: Ctx) -> None:
    k0 = 1 if c.option == "ID" else 0
    c.r.b.add_history_nodes(_id_list(c, k0, c.tr.off("node")))


def _define_transformation(c: Ctx) -> None:
    k0 = len(c.cards) - len(c.data_cards())
    tid = c.ints(k0, ["tranid"])[0]
    M = np.eye(4)
    for k in range(k0 + 1, len(c.cards)):
        card = c.cards[k]
        if not card.text.strip():
            continue
        f = c.split(k, [10] * 8)
        opt = f[0].strip().upper()
        a = [c.value(f[i] if i < len(f) else "", card, i, f"a{i}", 0.0) for i in range(1, 8)]
        T = np.eye(4)
        if opt == "TRANSL":
            T[:3, 3] = a[:3]
        elif opt == "SCALE":
            T[:3, :3] = np.diag([a[0] or 1.0, a[1] or 1.0, a[2] or 1.0])
        elif opt == "ROTATE":
            axis = np.array(a[:3])
            if np.linalg.norm(axis) == 0.0:
                raise InputError(f"{c.where(card)}: ROTATE needs a direction (A1, A2, A3)")
            axis = axis / np.linalg.norm(axis)
            th = math.radians(a[6])
            K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
            R = np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * K @ K
            p = np.array(a[3:6])
            T[:3, :3] = R
            T[:3, 3] = p - R @ p
        else:
            raise InputError(f"{c.where(card)}: transformation option {opt!r} is not supported yet (TRANSL, SCALE, ROTATE)")
        M = T @ M
    c.r.transforms[tid] = Transform(matrix=M)


def _ignore(c: Ctx) -> None:
    pass


HANDLERS = {
    "PARAMETER": _parameter,
    "PARAMETER_LOCAL": _parameter,
    "PARAMETER_EXPRESSION": _parameter_expression,
    "PARAMETER_EXPRESSION_LOCAL": _parameter_expression,
    "PARAMETER_DUPLICATION": _parameter_duplication,
    "TITLE": _title,
    "COMMENT": _ignore,
    "NODE": _node,
    "ELEMENT_SOLID": _element_solid,
    "ELEMENT_SHELL": _element_shell,
    "ELEMENT_SHELL_THICKNESS": _element_shell,
    "ELEMENT_BEAM": _element_beam,
    "ELEMENT_DISCRETE": _element_discrete,
    "ELEMENT_MASS": _element_mass,
    "PART": _part,
    "PART_INERTIA": _part_inertia,
    "SECTION_SOLID": _section_solid,
    "SECTION_SHELL": _section_shell,
    "SECTION_BEAM": _section_beam,
    "SECTION_DISCRETE": _section_discrete,
    "MAT_ELASTIC": _mat_elastic,
    "MAT_001": _mat_elastic,
    "MAT_NULL": _mat_null,
    "MAT_009": _mat_null,
    "MAT_PIECEWISE_LINEAR_PLASTICITY": _mat_plp,
    "MAT_024": _mat_plp,
    "MAT_PLASTIC_KINEMATIC": _mat_plastic_kinematic,
    "MAT_003": _mat_plastic_kinematic,
    "MAT_CRUSHABLE_FOAM": _mat_crushable_foam,
    "MAT_063": _mat_crushable_foam,
    "MAT_SPRING_ELASTIC": _mat_spring_elastic,
    "MAT_S01": _mat_spring_elastic,
    "MAT_DAMPER_VISCOUS": _mat_damper_viscous,
    "MAT_S02": _mat_damper_viscous,
    "MAT_SPRING_NONLINEAR_ELASTIC": _mat_spring_nonlinear,
    "MAT_S04": _mat_spring_nonlinear,
    "DEFINE_CURVE": _define_curve,
    "DEFINE_TABLE": _define_table,
    "DEFINE_TRANSFORMATION": _define_transformation,
    "MAT_RIGID": _mat_rigid,
    "MAT_020": _mat_rigid,
    "CONSTRAINED_RIGID_BODIES": _constrained_rigid_bodies,
    "CONSTRAINED_NODAL_RIGID_BODY": _constrained_nodal_rigid_body,
    "CONSTRAINED_EXTRA_NODES_NODE": _constrained_extra_nodes,
    "CONSTRAINED_EXTRA_NODES_SET": _constrained_extra_nodes,
    "CONSTRAINED_JOINT_SPHERICAL": _constrained_joint,
    "CONSTRAINED_JOINT_REVOLUTE": _constrained_joint,
    "CONSTRAINED_JOINT_CYLINDRICAL": _constrained_joint,
    "CONSTRAINED_JOINT_TRANSLATIONAL": _constrained_joint,
    "CONSTRAINED_SPOTWELD": _constrained_spotweld,
    "CONSTRAINED_JOINT_STIFFNESS_GENERALIZED": _joint_stiffness_generalized,
    "DEFINE_COORDINATE_SYSTEM": _define_coordinate_system,
    "SET_SHELL_LIST": _set_shell_list,
    "SET_SHELL": _set_shell_list,
    "LOAD_SHELL_SET": _load_shell,
    "LOAD_SHELL_ELEMENT": _load_shell,
    "LOAD_SEGMENT_SET": _load_segment,
    "LOAD_SEGMENT": _load_segment,
    "SET_NODE_LIST": _set_node_list,
    "SET_NODE_LIST_GENERATE": _set_generate,
    "SET_PART_LIST_GENERATE": _set_generate,
    "SET_SHELL_LIST_GENERATE": _set_generate,
    "SET_NODE_ADD": _set_add,
    "SET_PART_ADD": _set_add,
    "SET_SHELL_ADD": _set_add,
    "INITIAL_VELOCITY_NODE": _initial_velocity_node,
    "SET_NODE": _set_node_list,
    "SET_SEGMENT": _set_segment,
    "SET_PART_LIST": _set_part_list,
    "SET_PART": _set_part_list,
    "BOUNDARY_SPC_NODE": _boundary_spc,
    "BOUNDARY_SPC_SET": _boundary_spc,
    "BOUNDARY_PRESCRIBED_MOTION_NODE": _prescribed_motion,
    "BOUNDARY_PRESCRIBED_MOTION_SET": _prescribed_motion,
    "BOUNDARY_PRESCRIBED_MOTION_RIGID": _prescribed_motion,
    "INITIAL_VELOCITY": _initial_velocity,
    "INITIAL_VELOCITY_GENERATION": _initial_velocity_generation,
    "LOAD_BODY_X": _load_body,
    "LOAD_BODY_Y": _load_body,
    "LOAD_BODY_Z": _load_body,
    "LOAD_NODE_POINT": _load_node,
    "LOAD_RIGID_BODY": _load_rigid_body,
    "LOAD_NODE_SET": _load_node,
    "RIGIDWALL_PLANAR": _rigidwall_planar,
    "RIGIDWALL_PLANAR_FORCES": _rigidwall_planar,
    "RIGIDWALL_PLANAR_MOVING": _rigidwall_planar,
    "RIGIDWALL_PLANAR_MOVING_FORCES": _rigidwall_planar,
    "RIGIDWALL_PLANAR_FINITE": _rigidwall_planar,
    "RIGIDWALL_PLANAR_FINITE_FORCES": _rigidwall_planar,
    "RIGIDWALL_PLANAR_MOVING_FINITE": _rigidwall_planar,
    "RIGIDWALL_PLANAR_FINITE_MOVING": _rigidwall_planar,
    "RIGIDWALL_PLANAR_FINITE_MOVING_FORCES": _rigidwall_planar,
    "RIGIDWALL_GEOMETRIC_CYLINDER": _rigidwall_geometric,
    "RIGIDWALL_GEOMETRIC_PRISM": _rigidwall_geometric,
    "RIGIDWALL_GEOMETRIC_CYLINDER_MOTION": _rigidwall_geometric,
    "RIGIDWALL_GEOMETRIC_PRISM_MOTION": _rigidwall_geometric,
    "CONTROL_TERMINATION": _control_termination,
    "CONTACT_AUTOMATIC_SINGLE_SURFACE": _contact,
    "CONTACT_AUTOMATIC_NODES_TO_SURFACE": _contact,
    "CONTACT_AUTOMATIC_SURFACE_TO_SURFACE": _contact,
    "CONTACT_TIED_NODES_TO_SURFACE": _contact_tied,
    "CONTACT_TIED_SHELL_EDGE_TO_SURFACE": _contact_tied,
    "CONTACT_TIED_NODES_TO_SURFACE_OFFSET": _contact_tied,
    "CONTACT_TIED_SHELL_EDGE_TO_SURFACE_OFFSET": _contact_tied,
    "CONTACT_TIED_SHELL_EDGE_TO_SURFACE_BEAM_OFFSET": _contact_tied,
    "CONTACT_TIED_SHELL_EDGE_TO_SURFACE_CONSTRAINED_OFFSET": _contact_tied,
    "CONTACT_TIED_NODES_TO_SURFACE_CONSTRAINED_OFFSET": _contact_tied,
    "CONTROL_SHELL": _control_shell,
    "CONTROL_CONTACT": _control_contact,
    "INTEGRATION_BEAM": _integration_beam,
    "CONTROL_TIMESTEP": _control_timestep,
    "CONTROL_HOURGLASS": _control_hourglass,
    "CONTROL_BULK_VISCOSITY": _control_bulk_viscosity,
    "CONTROL_ENERGY": _ignore,  # energies are always computed
    "HOURGLASS": _hourglass,
    "DAMPING_GLOBAL": _damping_global,
    "DAMPING_PART_STIFFNESS": _damping_part_stiffness,
    "DAMPING_PART_STIFFNESS_SET": _damping_part_stiffness,
    "DATABASE_GLSTAT": _database_ascii,
    "DATABASE_MATSUM": _database_ascii,
    "DATABASE_NODOUT": _database_ascii,
    "DATABASE_RWFORC": _database_ascii,
    "DATABASE_SPCFORC": _database_ascii,
    "DATABASE_SWFORC": _database_ascii,
    "DATABASE_DEFORC": _database_ascii,
    "DATABASE_JNTFORC": _database_ascii,
    "DATABASE_RCFORC": _database_ascii,
    "DATABASE_HISTORY_NODE": _history_node,
    "DATABASE_HISTORY_NODE_SET": _ignore,
}


def write(model, path: str) -> None:
    """Write a model (or its ModelBuilder) as a keyword deck: see :mod:`warpcrash.io.keyword_writer`."""
    from .keyword_writer import write as _write

    _write(model, path)


def read(path: str, builder: ModelBuilder | None = None, strict: bool = False) -> ModelBuilder:
    """Read an LS-DYNA keyword deck (and its includes) into a ModelBuilder."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such deck file")
    return DeckReader(builder, strict).read(path)

#!/usr/bin/env python3
"""Structured fuzz harness for the avoidlab command line (see README.md here).

    fuzz_cli.py BINARY [--cases N] [--seed S] [-j J] [--timeout T] [--report]
    fuzz_cli.py BINARY --seed S --only 17,42 --verbose

Every case is generated from random.Random(f"{seed}:{index}") and the
binary's own `config --dump` / `config --keys`, so (binary, seed, index)
reproduces it exactly. A case is a subcommand, its flags and the input files
it needs; each runs in a fresh directory with `--out` inside it. The oracle
is applied to every case; the exit status is 1 when any case failed it.
Python 3.11 standard library only.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import dataclasses
import json
import math
import os
import random
import re
import resource
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import tomllib

# --------------------------------------------------------------------------
# Constants of the interface under test (docs/cli.md, config/config_io.h).

SUBCOMMANDS = ["run", "mc", "reproduce", "tune", "compare", "config", "estimators"]
SIM_COMMANDS = ["run", "mc", "reproduce", "tune", "compare"]
CONFIG_COMMANDS = SIM_COMMANDS + ["config"]
FLAGS = ["--config", "--overlay", "--set", "--estimator", "--runs", "--seed",
         "--threads", "--out", "--quiet", "--run-index", "--plots", "--tables",
         "--list", "--resume", "--dump", "--keys", "--help", "--version"]
MAX_CONFIG_BYTES = 4 << 20          # kMaxConfigFileBytes
MAX_KEY_PARTS = 32                  # kMaxTomlKeyParts
MAX_NESTING = 32                    # kMaxTomlNesting
MAX_ARG = 100_000                   # below Linux MAX_ARG_STRLEN (128 KiB)
RUNS_CAP = 3                        # runs of a "valid" case
BUDGET_CAPS = {"monte_carlo.runs": RUNS_CAP, "tuning.max_evaluations": 3,
               "tuning.validation_runs": 3, "tuning.starts": 3,
               "compare.sequential.batch": RUNS_CAP,
               "compare.sequential.max_runs": RUNS_CAP}
TUNE_BUDGET = {"tuning.max_evaluations": "2", "tuning.validation_runs": "2"}
CRASH_CODES = {128 + s: s for s in (4, 6, 7, 8, 11)}   # as a shell reports them
NLOPT_OK = ["LN_BOBYQA", "LN_SBPLX", "LN_NELDERMEAD", "LN_COBYLA", "LN_NEWUOA_BOUND",
            "LN_PRAXIS", "GN_DIRECT", "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "GN_ESCH"]

NUMERIC_SPECIALS = [
    "0", "-0", "0.0", "-0.0", "1", "-1", "1.0", "-1.0", "0.5", "1.5", "2.0", "1e2",
    "5e-324", "-5e-324", "2.2e-308", "2.2250738585072014e-308", "4.9e-325", "1e-300",
    "1e308", "-1e308", "1.7976931348623157e308", "1e400", "1e19", "-1e19",
    "9223372036854775807", "9223372036854775808", "-9223372036854775808",
    "-9223372036854775809", "99999999999999999999", "9007199254740993",
    "nan", "+nan", "-nan", "inf", "+inf", "-inf",
    "0x10", "0o17", "0b11", "1_000", "010", "1.", ".5", "1e", "+1", "--1", "1__0",
    "0x", "١", "1,5", "1 2",
]
WRONG_TYPES = [
    '"0.5"', '"x"', '""', "'literal'", "true", "false", "[1, 2]", "[]", "[[1], [2]]",
    "{a = 1}", "{}", "1979-05-27", "1979-05-27T07:32:00Z", "07:32:00",
    '"""multi\nline"""', '["default"]',
]


# --------------------------------------------------------------------------
# The key table (`config --keys`) and the dump (`config --dump`).

@dataclasses.dataclass
class Key:
    path: str
    default: str
    allowed: str
    kind: str = "string"        # float int bool enum string strings reals table tables
    lo: float = -math.inf
    hi: float = math.inf
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple = ()
    default_value: object = None

    @property
    def section(self) -> str:
        return self.path.rsplit(".", 1)[0]

    @property
    def name(self) -> str:
        return self.path.rsplit(".", 1)[1]


ROW = re.compile(r"^\| `([^`]+)` \| `(.*?)` \| (.*?) \| (.*?) \| (.*) \|$")
RANGE = re.compile(r"^([\[(])\s*([^,]+),\s*([^\])]+)([\])])$")


def parse_keys(markdown: str) -> dict[str, Key]:
    keys: dict[str, Key] = {}
    for line in markdown.splitlines():
        m = ROW.match(line.strip())
        # The keys of a list's elements ("compare.variant[].name") are not
        # paths of their own.
        if not m or m.group(1) == "key" or "[]" in m.group(1):
            continue
        k = Key(path=m.group(1), default=m.group(2), allowed=m.group(3).strip())
        r = RANGE.match(k.allowed)
        if r:
            k.kind = "float"
            k.lo, k.hi = float(r.group(2)), float(r.group(3))
            k.lo_open, k.hi_open = r.group(1) == "(", r.group(4) == ")"
        elif k.allowed == "true, false":
            k.kind = "bool"
        elif k.allowed == "string":
            k.kind = "string"
        elif k.allowed.startswith("array of reals in "):
            # Lists of numbers (scenario.scripted.heading_time): each in the
            # range; how they relate to each other is the component's check.
            k.kind = "reals"
            r = RANGE.match(k.allowed[len("array of reals in "):])
            if r:
                k.lo, k.hi = float(r.group(2)), float(r.group(3))
                k.lo_open, k.hi_open = r.group(1) == "(", r.group(4) == ")"
        elif k.allowed.startswith("array of"):
            k.kind = "strings"
        elif k.allowed.endswith("]] tables"):
            k.kind = "tables"
        elif "{" in k.allowed:
            k.kind = "table"
        else:
            k.kind = "enum"
            k.choices = tuple(c.strip() for c in k.allowed.split(","))
        try:
            k.default_value = tomllib.loads("x = " + k.default)["x"]
        except tomllib.TOMLDecodeError:
            k.default_value = None
        keys[k.path] = k
    return keys


def probe_integer_keys(binary: str, keys: dict[str, Key]) -> None:
    """A numeric key is an integer when `config --set key=<fraction>` says so."""
    def probe(k: Key) -> None:
        v = k.lo + 0.5 if math.isfinite(k.lo) else 0.5
        try:
            p = subprocess.run([binary, "config", "--set", f"{k.path}={v!r}"],
                               capture_output=True, text=True, timeout=30,
                               errors="replace")
            if "expected an integer" in p.stderr:
                k.kind = "int"
        except subprocess.TimeoutExpired:
            pass
    cands = [k for k in keys.values() if k.kind == "float"
             and isinstance(k.default_value, int) and not k.lo_open
             and math.isfinite(k.lo) and k.lo == int(k.lo)]
    with concurrent.futures.ThreadPoolExecutor(8) as ex:
        list(ex.map(probe, cands))


class Dump:
    """`config --dump` as sections of (name, value text) lines plus comments."""

    def __init__(self, text: str):
        self.sections: list[list] = []   # [name, [(kind, a, b)]]
        cur = None
        for line in text.splitlines():
            s = line.strip()
            if s.startswith("[") and s.endswith("]"):
                cur = [s[1:-1], []]
                self.sections.append(cur)
            elif cur is None:
                continue
            elif s.startswith("#") or not s:
                cur[1].append(("comment", line, None))
            else:
                k, v = s.split("=", 1)
                cur[1].append(("kv", k.strip(), v.strip()))


@dataclasses.dataclass
class Ctx:
    binary: str
    keys: dict
    sections: set
    dump_text: str
    dump: Dump

    @classmethod
    def load(cls, binary: str) -> "Ctx":
        def out(*a):
            p = subprocess.run([binary, *a], capture_output=True, text=True,
                               timeout=60, errors="replace")
            if p.returncode != 0 or not p.stdout.strip():
                raise SystemExit(f"fuzz_cli: `{binary} {' '.join(a)}` failed "
                                 f"({p.returncode}): {p.stderr.strip()[:300]}")
            return p.stdout
        keys = parse_keys(out("config", "--keys"))
        if not keys:
            raise SystemExit("fuzz_cli: `config --keys` printed no key table")
        probe_integer_keys(binary, keys)
        sections = set()
        for p in keys:
            parts = p.split(".")
            for i in range(1, len(parts)):
                sections.add(".".join(parts[:i]))
        dump_text = out("config", "--dump")
        return cls(binary, keys, sections, dump_text, Dump(dump_text))


# --------------------------------------------------------------------------
# Reference classification of config layers (TOML semantics, key table).

INVALID, VALID, UNSURE = "invalid", "valid", "unsure"


def fmt_float(x: float) -> str:
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(x)


def check_value(k: Key, v) -> str:
    if k.kind in ("float", "int"):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            return INVALID
        if isinstance(v, int):
            if not -2**63 <= v < 2**63:
                return INVALID
            x = float(v) if k.kind == "float" else v
        else:
            if k.kind == "int" or math.isnan(v):
                return INVALID
            x = v
        if x < k.lo or x > k.hi or (x == k.lo and k.lo_open) or (x == k.hi and k.hi_open):
            return INVALID
        return VALID
    if k.kind == "bool":
        return VALID if isinstance(v, bool) else INVALID
    if k.kind == "enum":
        return VALID if isinstance(v, str) and v in k.choices else INVALID
    if k.kind == "string":
        return VALID if isinstance(v, str) else INVALID
    if k.kind == "strings":
        return VALID if isinstance(v, list) and all(isinstance(s, str) for s in v) else INVALID
    if k.kind == "reals":
        if not isinstance(v, list) or any(
                isinstance(x, bool) or not isinstance(x, (int, float)) for x in v):
            return INVALID
        for x in map(float, v):
            if (math.isnan(x) or x < k.lo or x > k.hi or (x == k.lo and k.lo_open)
                    or (x == k.hi and k.hi_open)):
                return INVALID
        return UNSURE
    if k.kind == "table":
        return VALID if isinstance(v, dict) else INVALID
    if k.kind == "tables":
        return VALID if isinstance(v, list) and all(isinstance(t, dict) for t in v) else INVALID
    return UNSURE


SAFE_VALUES = {"scenario.obstacles": (1, 2), "monte_carlo.threads": (0, 1, 2),
               "monte_carlo.seed": tuple(range(0, 1001)), "monte_carlo.runs": (1, 2, 3)}


def is_safe(k: Key, v) -> bool:
    """Values every config must accept: the default, any enum choice, a bool."""
    if k.path in SAFE_VALUES and type(v) is int and v in SAFE_VALUES[k.path]:
        return True
    if k.kind in ("enum", "bool"):
        return check_value(k, v) == VALID
    if k.kind in ("float", "int") and isinstance(v, (int, float)) and not isinstance(v, bool):
        return check_value(k, v) == VALID and v == k.default_value and str(v) != "-0.0"
    return type(v) is type(k.default_value) and v == k.default_value


class Layers:
    """The config layers of one case, in the order the program applies them."""

    def __init__(self, ctx: Ctx, cmd: str):
        self.ctx, self.cmd = ctx, cmd
        self.invalid: list[str] = []
        self.unsure: list[str] = []
        self.history: dict[str, list] = {}   # path -> [(status, value, safe)]

    def _walk(self, d: dict, prefix: str, where: str) -> None:
        stack = [(d, prefix)]
        while stack:
            node, pre = stack.pop()
            for k, v in node.items():
                path = pre + k
                if path == "compare" and pre == "" and self.cmd == "compare":
                    continue   # the plan's own section: explicit expectations
                if path in self.ctx.keys:
                    key = self.ctx.keys[path]
                    st = check_value(key, v)
                    if key.kind in ("table", "tables") and st == VALID and v:
                        self.unsure.append(f"{where}: {path} contents")
                    self.history.setdefault(path, []).append(
                        (st, v, st == VALID and is_safe(key, v)))
                elif path in self.ctx.sections:
                    if isinstance(v, dict):
                        stack.append((v, path + "."))
                    else:
                        self.invalid.append(f"{where}: {path} is a section")
                else:
                    self.invalid.append(f"{where}: unknown key {path[:60]}")

    def add_toml(self, data: bytes, where: str) -> None:
        if len(data) > MAX_CONFIG_BYTES:
            self.invalid.append(f"{where}: {len(data)} bytes > 4 MiB")
            return
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:
            self.invalid.append(f"{where}: invalid UTF-8")
            return
        try:
            d = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            self.invalid.append(f"{where}: TOML syntax ({str(e)[:60]})")
            return
        except RecursionError:
            self.unsure.append(f"{where}: too deep for tomllib")
            return
        self._walk(d, "", where)

    def add_set(self, text: str | bytes) -> None:
        where = "--set"
        if isinstance(text, bytes):
            try:
                text = text.decode("utf-8")
            except UnicodeDecodeError:
                # Only a string key could take it (as a bare word).
                k = text.split(b"=", 1)[0].decode("ascii", "replace")
                kk = self.ctx.keys.get(k)
                if kk and kk.kind in ("string",):
                    self.unsure.append(f"--set {k}: non-UTF-8 bare word")
                else:
                    self.invalid.append(f"--set {k}: non-UTF-8 value")
                return
        eq = text.find("=")
        if eq <= 0:
            self.invalid.append(f"{where} {text[:40]!r}: no key=value")
            return
        key, value = text[:eq], text[eq + 1:]
        if not re.fullmatch(r"[A-Za-z0-9_.]+", key) or key.count(".") >= MAX_KEY_PARTS:
            self.invalid.append(f"{where}: invalid key {key[:40]!r}")
            return
        try:
            d = tomllib.loads(f"{key} = {value}")
        except tomllib.TOMLDecodeError:
            try:
                d = tomllib.loads(f"{key} = {json.dumps(value)}")
            except (tomllib.TOMLDecodeError, RecursionError):
                self.invalid.append(f"{where}: key {key[:40]!r} does not parse")
                return
            if "\n" in value or "\r" in value:
                self.unsure.append(f"{where} {key}: multi-line bare word")
        except RecursionError:
            self.unsure.append(f"{where}: too deep for tomllib")
            return
        if any(c in value for c in "[{") and value.count("[") + value.count("{") > MAX_NESTING:
            self.unsure.append(f"{where}: nesting limit")
        self._walk(d, "", f"--set {key[:40]}")

    def add_value(self, path: str, value) -> None:
        """--runs/--seed/--threads/--estimator and the harness's guards."""
        k = self.ctx.keys[path]
        st = check_value(k, value)
        self.history.setdefault(path, []).append((st, value, st == VALID))

    def verdict(self) -> tuple[str, list[str]]:
        """('reject'|'any'|'accept', reasons)."""
        inv, uns, unsafe = list(self.invalid), list(self.unsure), []
        for path, h in self.history.items():
            last = h[-1]
            if last[0] == INVALID:
                inv.append(f"{path} = {short(last[1])}")
            elif any(x[0] == INVALID for x in h[:-1]):
                uns.append(f"{path}: invalid value overridden by a later layer")
            elif not last[2]:
                unsafe.append(path)
        if inv:
            return "reject", inv
        if uns or unsafe:
            return "any", uns + [f"non-default {p}" for p in unsafe]
        return "accept", []

    def final(self, path: str):
        """The resolved value of a key when every layer of it is valid."""
        h = self.history.get(path)
        if not h:
            return self.ctx.keys[path].default_value
        return h[-1][1] if h[-1][0] == VALID else None


def short(v, n=40) -> str:
    s = repr(v)
    return s if len(s) <= n else s[:n] + f"...({len(s)} chars)"


# --------------------------------------------------------------------------
# Cases.

@dataclasses.dataclass
class Case:
    index: int
    seed: int
    cmd: str
    args: list                 # str | bytes; "{CASE}" is the case directory
    files: dict                # relative path -> bytes | ("fifo",) | ("dir",) | ("huge", kind, n)
    expect: str                # accept | reject | fail | any
    why: list
    runs: int | None           # runs.csv rows expected on exit 0
    out: str | None            # the output directory ("{CASE}/..."), None = cwd/results/<cmd>
    watch: dict                # relative path -> bytes that must survive unchanged
    labels: list               # what was mutated
    hints: list                # names an exit-2 message may name
    tables: list | None = None
    compare_variants: list | None = None
    extra_out: list | None = None    # further directories the case may write (tune --resume)
    check_dump: bool = False
    help: bool = False


class Builder:
    def __init__(self, ctx: Ctx, seed: int, index: int):
        self.ctx = ctx
        self.rng = random.Random(f"avoidlab-fuzz:{seed}:{index}")
        self.seed, self.index = seed, index
        self.cmd = "mc"
        self.config_file: str | None = None      # argument of --config
        self.overlay_args: list[str] = []
        self.sets: list = []                     # --set texts (mutations)
        self.guard_sets: list[str] = []
        self.flags: list = []                    # further flag tokens
        self.trailing: list = []                 # a flag without its value
        self.files: dict = {}
        self.layers_src: list = []               # ("file", rel) | ("set", text) | ("value", path, v)
        self.cli_expect: list[tuple[str, str]] = []
        self.labels: list[str] = []
        self.int_mutated: set[str] = set()  # flags given a mutated integer
        self.hints: list[str] = []
        self.runs_flag: str | None = None        # value text of --runs
        self.runs_mutated = False
        self.out = "{CASE}/out"
        self.out_flag = True
        self.quiet = True
        self.watch: dict = {}
        self.touched: set[str] = set()
        self.estimator_flag: str | None = None
        self.tables = None
        self.compare_variants = None
        self.extra_out = None
        self.check_dump = False
        self.help = False
        self.threads_flag: str | None = None
        self.seed_flag: str | None = None
        self.tune_list = False       # tune --list
        self.config_keys = False     # config --keys
        self.tables_set = False      # --tables given by a mutation

    # ---- helpers
    def expect(self, what: str, why: str) -> None:
        self.cli_expect.append((what, why))

    def pick_key(self, kinds=None, prefix=None) -> Key:
        ks = [k for k in self.ctx.keys.values()
              if (kinds is None or k.kind in kinds) and (prefix is None or k.path.startswith(prefix))]
        return self.rng.choice(ks)

    # ---- values
    def numeric_value(self, k: Key) -> str:
        r = self.rng
        c = []
        for b, toward in ((k.lo, math.inf), (k.hi, -math.inf)):
            if math.isfinite(b):
                if k.kind == "int":
                    c += [str(int(b)), str(int(b) - 1), str(int(b) + 1)]
                else:
                    c += [fmt_float(b), str(int(b)) if b == int(b) else fmt_float(b),
                          fmt_float(math.nextafter(b, -toward)), fmt_float(math.nextafter(b, toward))]
        if r.random() < 0.5 and c:
            return r.choice(c)
        return r.choice(NUMERIC_SPECIALS)

    def valid_extreme(self, k: Key) -> str | None:
        """An in-range value at an extreme of the key's range."""
        c = []
        if k.kind == "int":
            lo = int(k.lo) if math.isfinite(k.lo) else -2**63
            hi = int(k.hi) if math.isfinite(k.hi) else 2**63 - 1
            c = [str(lo), str(hi), str(lo + 1), str(hi - 1)]
        elif k.kind == "float":
            if math.isfinite(k.lo):
                c.append(fmt_float(k.lo if not k.lo_open else math.nextafter(k.lo, math.inf)))
                if k.lo == 0:
                    c += ["5e-324", "2.2e-308", "1e-300", "1e-9", "1e-6"]
                    c += [] if k.lo_open else ["-0.0", "0"]
            if math.isfinite(k.hi):
                c.append(fmt_float(k.hi if not k.hi_open else math.nextafter(k.hi, -math.inf)))
            else:
                c += ["1e308", "1.7976931348623157e308", "1e19", "9223372036854775807", "1e9"]
        elif k.kind in ("enum", "bool"):
            c = [f'"{x}"' if k.kind == "enum" else x for x in (k.choices or ("true", "false"))]
        c = [x for x in c if check_value(k, tomllib.loads("x = " + x)["x"]) == VALID]
        return self.rng.choice(c) if c else None

    def apply_extremes(self) -> None:
        """Valid values at the ends of their ranges (where validation lets crashes through)."""
        edits = []
        for _ in range(self.rng.choice([1, 1, 2, 2, 3])):
            k = self.pick_key(kinds=("float", "int"))
            if k.path.startswith("tuning.") and self.cmd != "tune":
                continue
            v = self.valid_extreme(k)
            if v is not None:
                edits.append(("set", k, v, f"{k.path}={v} (valid extreme)"))
        if not edits:
            k = self.ctx.keys["scenario.safety_radius"]
            edits.append(("set", k, "5e-324", f"{k.path}=5e-324 (valid extreme)"))
        edits = self.cap_edits(edits)
        for e in edits:
            self.labels.append(e[3])
            self.touched.add(e[1].path)
        mode = self.rng.choice(["file", "overlay", "set", "set"])
        if mode == "set":
            for t in self.set_texts(edits):
                self.sets.append(t)
                self.layers_src.append(("set", t))
        else:
            name = f"in/{mode}.toml"
            self.files[name] = self.render_file(edits, base=(mode == "file"),
                                                style=self.rng.choice(["tables", "dotted"])).encode()
            self.layers_src.append(("file", name))
            if mode == "file":
                self.config_file = "{CASE}/" + name
            else:
                self.overlay_args.append("{CASE}/" + name)

    def typo(self, word: str) -> str:
        r = self.rng
        if not word:
            return "x"
        ops = ["drop", "swap", "double", "upper", "suffix", "space", "dash"]
        op = r.choice(ops)
        i = r.randrange(len(word))
        if op == "drop" and len(word) > 1:
            w = word[:i] + word[i + 1:]
        elif op == "swap" and len(word) > 1:
            i = min(i, len(word) - 2)
            w = word[:i] + word[i + 1] + word[i] + word[i + 2:]
        elif op == "double":
            w = word[:i] + word[i] + word[i:]
        elif op == "upper":
            w = word.upper() if word.upper() != word else word.lower() + "x"
        elif op == "space":
            w = word + " "
        elif op == "dash":
            w = word.replace("_", "-") if "_" in word else word + "-"
        else:
            w = word + r.choice(["s", "_", "2", "x"])
        return w if w != word else word + "x"

    def value_for(self, k: Key) -> tuple[str, str]:
        """(TOML value text, label) for a mutation of key k."""
        r = self.rng
        roll = r.random()
        if k.kind in ("float", "int"):
            if roll < 0.75:
                v = self.numeric_value(k)
                return v, "numeric"
            return r.choice(WRONG_TYPES), "wrong type"
        if k.kind == "bool":
            if roll < 0.3:
                return r.choice(["true", "false"]), "bool"
            return r.choice(["True", "FALSE", "1", "0", '"true"', "yes", "on", "[true]", "nan"]), "bool typo"
        if k.kind == "enum":
            if roll < 0.3:
                return f'"{r.choice(k.choices)}"', "choice"
            if roll < 0.8:
                return json.dumps(self.typo(r.choice(k.choices))), "enum typo"
            return r.choice(WRONG_TYPES + ["1", "0.5", "nan"]), "wrong type"
        if k.kind == "string":
            if k.path.endswith("algorithm"):
                pool = NLOPT_OK + ["LN_NOPE", "LD_LBFGS", "G_MLSL_LDS", "GN_MLSL_LDS", "ln_sbplx", ""]
                if roll < 0.7:
                    return json.dumps(r.choice(pool)), "algorithm"
            if k.path.endswith("objective") and roll < 0.7:
                return json.dumps(r.choice(["s1", "3 s1 + failure_rate", "2 s1 + speed", "",
                                            "s1 +", "1e308 s1", "nan s1", "-1 s1", "s1_ob2",
                                            "miss + timeout_rate + surrogate"])), "objective"
            return r.choice(WRONG_TYPES + ['"x"', "1", "true"]), "string"
        if k.kind == "reals":
            return r.choice(["[]", "[0]", "[1, 2, 3]", "[-1, 0]", '["x"]', "[nan]",
                             "[1e400]", "1", "[[1]]", "[0, 0]"]), "reals"
        if k.kind == "strings":
            return r.choice(['["default"]', "[]", '["default", "track.update_every"]',
                             '["estimator.q_rnage"]', '["sim.dt"]', '"default"', "[1]",
                             "[[]]", '["estimator.cartesian.q_position"]',
                             '["estimator.propagator=rk4"]', '["estimator.a1=3"]',
                             '["default", "default"]', '[""]']), "strings"
        return r.choice(["{}", '{ "estimator.a1" = { lo = 0.01, hi = 10 } }',
                         '{ "estimator.a1" = { lo = 5, hi = 0.5 } }',
                         '{ "estimator.q_range" = { lo = 0, hi = 1, scale = "log" } }',
                         '{ "estimator.a1" = { low = 3 } }', "1", '"x"', "[]",
                         '{ "estimator.delta" = { hi = 1.2 } }']), "table"

    def long_value(self) -> str:
        n = self.rng.choice([1000, 20000, MAX_ARG - 200, 300_000])
        body = self.rng.choice(["a", "é", "\\u00e9", " ", "\\\\"]) * n
        return f'"{body}"'

    def deep_key(self, k: Key) -> str:
        n = self.rng.choice([MAX_KEY_PARTS, MAX_KEY_PARTS + 1, 100, 3000])
        return k.section + "." + ".".join(["a"] * n)

    def deep_value(self) -> str:
        n = self.rng.choice([MAX_NESTING + 1, 100, 1000, 5000])
        kind = self.rng.random()
        if kind < 0.5:
            return "[" * n + "1" + "]" * n
        if kind < 0.7:
            return "[" * n
        return "{a = " * n + "1" + "}" * n

    # ---- config mutations
    def config_edits(self, n: int, allow_file_ops: bool) -> list[tuple]:
        """Edits: (op, key, value_text, label)."""
        edits = []
        for _ in range(n):
            k = self.pick_key()
            roll = self.rng.random()
            if roll < 0.62:
                v, lab = self.value_for(k)
                edits.append(("set", k, v, f"{k.path}={short(v, 30)} ({lab})"))
            elif roll < 0.68:
                edits.append(("set", k, self.long_value(), f"{k.path}=<long string>"))
            elif roll < 0.73:
                edits.append(("deepvalue", k, self.deep_value(), f"{k.path}=<deep nesting>"))
            elif roll < 0.77:
                edits.append(("deepkey", k, "1", f"<{k.section}.a.a... key>"))
            elif roll < 0.84:
                typo = self.typo(k.name)
                full = k.section + "." + typo
                if full in self.ctx.keys or full in self.ctx.sections or " " in typo:
                    typo = k.name + "_x"
                edits.append(("rename", k, typo, f"rename {k.path} -> {typo}"))
            elif roll < 0.89:
                edits.append(("dup", k, self.value_for(k)[0] if self.rng.random() < 0.5 else k.default,
                              f"duplicate {k.path}"))
            elif allow_file_ops and roll < 0.95:
                edits.append(("delete", k, None, f"delete {k.path}"))
            elif allow_file_ops:
                edits.append(("rmsection", k, None, f"remove [{k.section}]"))
            else:
                v, lab = self.value_for(k)
                edits.append(("set", k, v, f"{k.path}={short(v, 30)} ({lab})"))
        return edits

    def cap_edits(self, edits: list) -> list:
        """Budget keys: a valid value above the cap is lowered to the cap."""
        out = []
        for e in edits:
            op, k, v = e[0], e[1], e[2]
            if op in ("set", "dup") and k.path in BUDGET_CAPS and v is not None:
                try:
                    x = tomllib.loads("x = " + v)["x"]
                    if check_value(k, x) == VALID and x > BUDGET_CAPS[k.path]:
                        e = (op, k, str(BUDGET_CAPS[k.path]), e[3] + " (capped)")
                except (tomllib.TOMLDecodeError, RecursionError, TypeError):
                    pass
            out.append(e)
        return out

    def render_file(self, edits: list, base: bool, style: str) -> str:
        """A TOML text: the dump with the edits (base) or only the edits (overlay)."""
        comments = self.rng.random() < 0.3
        if base:
            # A compare case appends its own [compare] tables (compare_plan).
            secs = [[name, [list(x) for x in lines]] for name, lines in self.ctx.dump.sections
                    if self.cmd != "compare" or name.split(".")[0] != "compare"]
        else:
            secs = []
        top: list[str] = []

        def section(name):
            for s in secs:
                if s[0] == name:
                    return s
            s = [name, []]
            secs.append(s)
            return s

        for op, k, v, _ in edits:
            if op == "rmsection":
                secs = [s for s in secs if s[0] != k.section]
                continue
            if op == "deepkey":
                top.append(f"{self.deep_key(k)} = 1")
                continue
            s = section(k.section)
            idx = next((i for i, x in enumerate(s[1]) if x[0] == "kv" and x[1] == k.name), None)
            if op == "delete":
                if idx is not None:
                    del s[1][idx]
            elif op in ("set", "deepvalue"):
                if idx is not None:
                    s[1][idx][2] = v
                else:
                    s[1].append(["kv", k.name, v])
            elif op == "rename":
                if idx is not None:
                    s[1][idx][1] = v
                else:
                    s[1].append(["kv", v, k.default])
            elif op == "dup":
                if idx is None:
                    s[1].append(["kv", k.name, k.default])
                s[1].append(["kv", k.name, v])
        lines = list(top)
        for name, items in secs:
            kvs = [x for x in items if x[0] == "kv" or comments]
            if style == "dotted" and not base:
                for x in kvs:
                    if x[0] == "kv":
                        lines.append(f"{name}.{x[1]} = {x[2]}")
                continue
            lines.append(f"[{name}]")
            for x in kvs:
                lines.append(x[1] if x[0] == "comment" else f"{x[1]} = {x[2]}")
            lines.append("")
        return "\n".join(lines) + "\n"

    def damage(self, data: bytes) -> tuple[bytes, str]:
        r = self.rng
        op = r.choice(["truncate", "insert", "insert", "delete", "dupline", "swaplines",
                       "colon", "insert_line_start"])
        if not data:
            return b"[", "bracket"
        pos = r.randrange(len(data) + 1)
        stray = r.choice([b"[", b"]", b"{", b"}", b"\"", b"'", b"=", b"\x00", b"\xff",
                          b"\xc3\x28", b"\xed\xa0\x80", b"\x01", b"\x1b", b"\x7f", b"\r",
                          b"\t", b"#", b"[[", b"]]", b"\\", b"\xc0\xaf"])
        if op == "truncate":
            return data[:pos], f"truncate at {pos}"
        if op == "insert":
            return data[:pos] + stray + data[pos:], f"insert {stray!r} at {pos}"
        if op == "insert_line_start":
            lines = data.split(b"\n")
            i = r.randrange(len(lines))
            lines[i] = stray + lines[i]
            return b"\n".join(lines), f"insert {stray!r} at line {i + 1}"
        if op == "delete":
            pos = min(pos, len(data) - 1)
            return data[:pos] + data[pos + 1:], f"delete byte {pos}"
        lines = data.split(b"\n")
        i, j = r.randrange(len(lines)), r.randrange(len(lines))
        if op == "dupline":
            lines.insert(j, lines[i])
            return b"\n".join(lines), f"duplicate line {i + 1}"
        if op == "swaplines":
            lines[i], lines[j] = lines[j], lines[i]
            return b"\n".join(lines), f"swap lines {i + 1},{j + 1}"
        lines[i] = lines[i].replace(b"=", b":", 1)
        return b"\n".join(lines), f"'=' -> ':' on line {i + 1}"

    def set_texts(self, edits: list) -> list:
        out = []
        for op, k, v, _ in edits:
            if op in ("set", "deepvalue"):
                t = f"{k.path}={v}"
                out.append(t if len(t) <= MAX_ARG else t[:MAX_ARG])
            elif op == "rename":
                out.append(f"{k.section}.{v}={k.default}")
            elif op == "dup":
                out += [f"{k.path}={k.default}", f"{k.path}={v}"]
            elif op == "deepkey":
                out.append(f"{self.deep_key(k)}=1")
        return out

    def apply_config_mutation(self, n: int) -> None:
        """Mutated config through --config, --overlay or --set."""
        mode = self.rng.choices(["file", "overlay", "set"], [40, 25, 35])[0]
        edits = self.cap_edits(self.config_edits(n, allow_file_ops=(mode == "file")))
        for e in edits:
            self.labels.append(e[3])
            if e[0] in ("set", "dup", "deepvalue"):
                self.touched.add(e[1].path)
        damaged = False
        if mode in ("file", "overlay"):
            text = self.render_file(edits, base=(mode == "file"),
                                    style=self.rng.choice(["tables", "dotted"])).encode()
            if self.rng.random() < 0.25:
                text, lab = self.damage(text)
                self.labels.append("damage: " + lab)
                damaged = True
            name = "in/config.toml" if mode == "file" else "in/overlay.toml"
            self.files[name] = text
            self.layers_src.append(("file", name))
            if mode == "file":
                self.config_file = "{CASE}/" + name
            else:
                if self.rng.random() < 0.3:       # an overlay on a valid base file
                    self.files["in/base.toml"] = self.ctx.dump_text.encode()
                    self.config_file = "{CASE}/in/base.toml"
                    self.layers_src.insert(0, ("file", "in/base.toml"))
                self.overlay_args.append("{CASE}/" + name)
        else:
            for t in self.set_texts(edits):
                if self.rng.random() < 0.1:
                    b, lab = self.damage(t.encode())
                    b = b.replace(b"\x00", b"")
                    self.labels.append("damage: " + lab)
                    t = b.decode("utf-8") if _utf8(b) else b
                    damaged = True
                self.sets.append(t)
                self.layers_src.append(("set", t))
        if damaged:
            self.touched = set()    # the damage may drop any mutated line
        else:
            for e in edits:
                if e[0] == "deepvalue":
                    self.expect("reject", f"{e[1].path}: nesting deeper than {MAX_NESTING}")
                elif e[0] == "deepkey":
                    self.expect("reject", f"a dotted key of more than {MAX_KEY_PARTS} parts")

    def apply_combo(self) -> None:
        """A valid combination of estimators, propagator, belief, failure policy."""
        r = self.rng
        choice = {
            "estimator.obstacles": r.choice(self.ctx.keys["estimator.obstacles"].choices),
            "estimator.destination": r.choice(self.ctx.keys["estimator.obstacles"].choices),
            "estimator.propagator": r.choice(self.ctx.keys["estimator.propagator"].choices),
            "sim.belief": r.choice(self.ctx.keys["sim.belief"].choices),
            "sim.on_track_failure": r.choice(self.ctx.keys["sim.on_track_failure"].choices),
        }
        for p in ["guidance.law", "estimator.cvode.method", "estimator.cvode.nonlinear_solver",
                  "estimator.cartesian.frame", "estimator.smoother.robust_loss",
                  "estimator.q_interpretation", "process_noise.interpretation",
                  "scenario.obstacles", "metrics.enabled", "guidance.latch"]:
            if p in self.ctx.keys and r.random() < 0.3:
                k = self.ctx.keys[p]
                choice[p] = r.choice(k.choices) if k.choices else (
                    r.choice([True, False]) if k.kind == "bool" else r.choice([1, 2]))
        texts = {p: (json.dumps(v) if isinstance(v, str) else
                     ("true" if v is True else "false" if v is False else str(v)))
                 for p, v in choice.items()}
        if r.random() < 0.4:   # valid but extreme values
            for _ in range(r.randint(1, 2)):
                k = self.pick_key(kinds=("float", "int"))
                if k.path.startswith("tuning."):
                    continue
                v = self.valid_extreme(k)
                if v is not None:
                    texts[k.path] = v
        self.labels.append("combo: " + ", ".join(f"{p.split('.')[-1]}={t}" for p, t in texts.items()))
        edits = self.cap_edits([("set", self.ctx.keys[p], t, "") for p, t in texts.items()])
        self.touched |= set(texts)
        mode = r.choice(["file", "overlay", "set", "set"])
        if mode == "set":
            for t in self.set_texts(edits):
                self.sets.append(t)
                self.layers_src.append(("set", t))
        else:
            name = f"in/{mode}.toml"
            self.files[name] = self.render_file(edits, base=(mode == "file"),
                                                style=r.choice(["tables", "dotted"])).encode()
            self.layers_src.append(("file", name))
            if mode == "file":
                self.config_file = "{CASE}/" + name
            else:
                self.overlay_args.append("{CASE}/" + name)
        if r.random() < 0.15 and choice["estimator.obstacles"] == choice["estimator.destination"]:
            self.estimator_flag = choice["estimator.obstacles"]

    # ---- command-line mutations
    INT_FLAG_BAD = {
        "": "reject", "0x10": "reject", "0X2": "reject", "0b1": "reject", "0o7": "reject",
        "-1": "reject", "9223372036854775808": "reject", "99999999999999999999": "reject",
        "18446744073709551616": "reject", "-9223372036854775809": "reject",
        "1.5": "reject", "1.0": "reject", "1e2": "reject", "2.": "reject", ".5": "reject",
        "inf": "reject", "nan": "reject", "abc": "reject", "1a": "reject", "+1": "reject",
        " 1": "reject", "1 ": "reject", "1_0": "reject", "010": "reject", "١": "reject",
        "--1": "reject", "1,2": "reject", "0x": "reject", "-0": "any", "00": "reject",
    }

    def int_flag_value(self, flag: str) -> tuple[str, str]:
        r = self.rng
        v = r.choice(list(self.INT_FLAG_BAD))
        exp = self.INT_FLAG_BAD[v]
        if flag == "--run-index" and v == "9223372036854775808":
            exp = "any"     # may be an unsigned index
        if flag == "--runs" and v == "-0":
            exp = "reject"  # 0 runs is out of range
        if r.random() < 0.25:   # range ends
            lim = {"--runs": (1, 100000000), "--seed": (0, 9007199254740991),
                   "--threads": (0, 1024), "--run-index": (0, None)}[flag]
            lo, hi = lim
            c = [(str(lo - 1), "reject"), (str(lo), "any")]
            if hi is not None:
                c += [(str(hi + 1), "reject")]
            if flag in ("--seed",):
                c += [(str(hi), "any")]
            v, exp = r.choice(c)
        return v, exp

    def apply_cli_mutation(self) -> None:
        r = self.rng
        cmd = self.cmd
        int_flags = ["--seed", "--threads"] + (["--runs"] if cmd != "config" else [])
        if cmd == "run":
            int_flags.append("--run-index")
        kinds = ["int", "int", "int", "missing", "repeat", "unknown", "set_damage",
                 "estimator", "empty", "positional", "drop_out", "drop_quiet"]
        if cmd == "reproduce":
            kinds += ["tables", "tables"]
        if cmd == "tune":
            kinds += ["resume", "list"]
        if cmd == "config":
            kinds += ["dumpkeys"]
        kind = r.choice(kinds)
        if kind == "int":
            f = r.choice(int_flags)
            # A second mutation of the same flag would replace the first
            # value but keep its expectation: mutate each flag once.
            if f in self.int_mutated:
                return
            self.int_mutated.add(f)
            v, exp = self.int_flag_value(f)
            self.set_int_flag(f, v)
            self.expect(exp, f"{f} {v!r}")
            self.labels.append(f"{f} {v!r}")
        elif kind == "missing":
            f = r.choice(["--runs", "--seed", "--threads", "--config", "--overlay", "--set",
                          "--out", "--estimator"] + (["--tables"] if cmd == "reproduce" else [])
                         + (["--run-index"] if cmd == "run" else [])
                         + (["--resume"] if cmd == "tune" else []))
            self.trailing = [f]
            self.expect("reject", f"{f} without a value")
            self.labels.append(f"{f} <missing value>")
        elif kind == "repeat":
            f = r.choice(["--runs", "--seed", "--threads", "--quiet", "--estimator", "--out",
                          "--config"])
            if f == "--runs":
                self.flags += ["--runs", str(r.randint(1, RUNS_CAP))]
                self.runs_mutated = True
            elif f == "--seed":
                self.flags += ["--seed", str(r.randint(0, 5))]
            elif f == "--threads":
                self.flags += ["--threads", str(r.randint(1, 2))]
            elif f == "--quiet":
                self.flags += ["--quiet"]
            elif f == "--estimator":
                self.flags += ["--estimator", r.choice(self.ctx.keys["estimator.obstacles"].choices)]
                self.touched |= {"estimator.obstacles", "estimator.destination"}
            elif f == "--out":
                self.flags += ["--out", "{CASE}/out2"]
                self.extra_out = ["{CASE}/out2"]
            else:
                self.files["in/repeat.toml"] = b"[sim]\ndt = 0.02\n"
                self.flags += ["--config", "{CASE}/in/repeat.toml"]
            self.expect("any", f"repeated {f}")
            self.labels.append(f"repeated {f}")
        elif kind == "unknown":
            tok = r.choice(["--runz", "--bogus", "--bogus=1", "-x", "---runs", "--RUNS", "-runs",
                            "--run_index", "--set-", "--", "--quiet=1", "--out=", "-",
                            "--" + "a" * 5000, "--config=", "--\xe9", b"--\xff"])
            if tok == "--":
                self.flags += ["--", "extra"]
                self.hints.append("extra")
            elif tok in ("--bogus", "--runz"):
                self.flags += [tok, "1"]
            elif tok == "--out=":
                self.out_flag = False
                self.flags += [tok]
            else:
                self.flags += [tok]
            # CLI11 takes --flag=1 for a flag, so that one may pass.
            self.expect("any" if tok == "--quiet=1" else "reject", f"unknown flag {short(tok, 30)}")
            self.labels.append(f"unknown flag {short(tok, 30)}")
            self.hints.append(tok if isinstance(tok, str) else "--")
        elif kind == "set_damage":
            t = r.choice(["", "=", "=1", "sim.dt", "sim.dt=", ".=1", "sim..dt=1", "sim.dt==1",
                          " sim.dt=1", "SIM.DT=1", "sim.dt =1", "sim-dt=1", "sim.dt.x=1",
                          "sim=1", "sim={dt=0.5}", "estimator.cvode=1", "tuning.bounds=1",
                          "a" * 2000 + "=1", "sim.dt=0.02\nsim.belief=\"truth\"",
                          "\u00e9=1", "sim.dt=\u00a00.5"])
            self.sets.append(t)
            self.layers_src.append(("set", t))
            self.labels.append(f"--set {short(t, 30)}")
        elif kind == "estimator":
            registered = list(self.ctx.keys["estimator.obstacles"].choices)
            v = r.choice(registered + ["", "Spherical_EKF", "spherical", "spherical_ekf ",
                                       "cartesian_ekf,batch_smoother", "ekf", "\u00e9"])
            self.estimator_flag = v
            self.labels.append(f"--estimator {v!r}")
        elif kind == "empty":
            f = r.choice(["--config", "--overlay", "--set", "--out", "--estimator"]
                         + (["--tables"] if cmd == "reproduce" else [])
                         + (["--resume"] if cmd == "tune" else []))
            if f == "--out":
                self.out_flag = False
                self.out = None
            self.flags += [f, ""]
            self.expect("reject", f"{f} ''")
            self.labels.append(f"{f} ''")
        elif kind == "positional":
            self.flags += [r.choice(["extra", "mc", "1", "-", "a=b", "--"])]
            if self.flags[-1] == "--":
                self.flags.append("x")
            self.hints.append(self.flags[-1])
            self.expect("reject", "a positional argument")
            self.labels.append(f"positional {self.flags[-1]!r}")
        elif kind == "drop_out":
            self.out_flag = False
            self.out = None
            self.labels.append("no --out (writes results/<command> in the cwd)")
        elif kind == "drop_quiet":
            self.quiet = False
            self.labels.append("no --quiet")
        elif kind == "tables":
            v, exp = r.choice([("2", "accept"), ("3", "accept"), ("4", "accept"), ("2,3", "accept"),
                               ("2,3,4", "accept"), ("2,2", "any"), ("5", "reject"), ("1", "reject"),
                               ("0", "reject"), ("2,", "reject"), (",", "reject"), (",2", "reject"),
                               ("x", "reject"), ("0x2", "reject"), ("-2", "reject"),
                               ("2 3", "reject"), ("+2", "reject"), ("02", "reject"),
                               ("9223372036854775808", "reject"), ("2;3", "reject")])
            self.tables = (sorted(set(int(x) for x in v.split(",")))
                           if re.fullmatch(r"[234](,[234])*", v) else None)
            self.flags += ["--tables", v]
            self.expect(exp, f"--tables {v!r}")
            self.labels.append(f"--tables {v!r}")
            self.tables_set = True
        elif kind == "resume":
            what = r.choice(["nonexistent", "dir", "file", "fifo", "devnull", "sameout_empty"])
            if what == "nonexistent":
                self.flags += ["--resume", "{CASE}/in/nothing"]
                self.out_flag = False
                self.out = None
            elif what == "dir":
                self.files["in/rdir"] = ("dir",)
                self.flags += ["--resume", "{CASE}/in/rdir"]
                self.out_flag = False
                self.out = None
                self.extra_out = ["{CASE}/in/rdir"]
            elif what == "file":
                self.files["in/rfile"] = b"{}\n"
                self.flags += ["--resume", "{CASE}/in/rfile"]
                self.watch["in/rfile"] = b"{}\n"
                self.out_flag = False
                self.out = None
            elif what == "fifo":
                self.files["in/rfifo"] = ("fifo",)
                self.flags += ["--resume", "{CASE}/in/rfifo"]
                self.out_flag = False
                self.out = None
            elif what == "devnull":
                self.flags += ["--resume", "/dev/null"]
                self.out_flag = False
                self.out = None
            else:
                self.files["out"] = ("dir",)
                self.flags += ["--resume", "{CASE}/out"]
            self.expect("reject", f"--resume {what} (no journal)")
            self.labels.append(f"--resume {what}")
        elif kind == "list":
            self.flags += ["--list"]
            self.labels.append("--list")
            self.tune_list = True
        elif kind == "dumpkeys":
            f = r.choice([["--keys"], ["--dump"], ["--keys", "--dump"], ["--keys", "--keys"]])
            self.flags += f
            if f == ["--keys", "--dump"]:
                self.expect("reject", "--keys with --dump")
            elif f == ["--keys", "--keys"]:
                self.expect("any", "--keys twice")
            self.config_keys = "--keys" in f
            self.labels.append(" ".join(f))

    def set_int_flag(self, f: str, v: str) -> None:
        if f == "--runs":
            self.runs_flag = v
            self.runs_mutated = True
        elif f == "--seed":
            self.seed_flag = v
        elif f == "--threads":
            self.threads_flag = v
        else:
            self.flags += [f, v]

    def apply_special_file(self) -> None:
        """--config / --overlay at a directory, FIFO, device, missing or huge file."""
        r = self.rng
        flag = r.choice(["--config", "--config", "--overlay"])
        what = r.choice(["dir", "cwd", "fifo", "devzero", "devnull", "nonexistent", "huge_comment",
                         "huge_garbage", "huge_string", "over_limit", "empty", "longpath",
                         "symlink_loop", "slash", "dev_stdin", "procself"])
        exp = "reject"
        if what == "dir":
            self.files["in/adir"] = ("dir",)
            path = "{CASE}/in/adir"
        elif what == "cwd":
            path = "."
        elif what == "fifo":
            self.files["in/fifo.toml"] = ("fifo",)
            path = "{CASE}/in/fifo.toml"
        elif what == "devzero":
            path = "/dev/zero"
        elif what == "devnull":
            path = "/dev/null"
        elif what == "nonexistent":
            path = "{CASE}/in/missing.toml"
        elif what == "huge_comment":   # valid: a few MB of comments under the 4 MiB limit
            self.files["in/huge.toml"] = ("huge", "comment", r.choice([2, 3]) << 20)
            path = "{CASE}/in/huge.toml"
            exp = "any"
        elif what == "huge_garbage":
            self.files["in/huge.toml"] = ("huge", "garbage", 3 << 20)
            path = "{CASE}/in/huge.toml"
        elif what == "huge_string":    # one 3 MB string value of a numeric key
            self.files["in/huge.toml"] = ("huge", "string", 3 << 20)
            path = "{CASE}/in/huge.toml"
        elif what == "over_limit":     # valid TOML over the 4 MiB limit
            self.files["in/huge.toml"] = ("huge", "comment", MAX_CONFIG_BYTES + r.choice([1, 1 << 20]))
            path = "{CASE}/in/huge.toml"
        elif what == "empty":
            self.files["in/empty.toml"] = b""
            path = "{CASE}/in/empty.toml"
            exp = "accept" if self.cmd in ("mc", "run", "reproduce", "config") else "any"
        elif what == "longpath":
            path = "{CASE}/in/" + "a" * 300 + ".toml"
        elif what == "symlink_loop":
            self.files["in/loop.toml"] = ("symlink", "loop.toml")
            path = "{CASE}/in/loop.toml"
        elif what == "slash":
            path = "/"
        elif what == "dev_stdin":
            path = "/dev/stdin"
        else:
            path = "/proc/self/status"
        if flag == "--config":
            self.config_file = path
        else:
            self.overlay_args.append(path)
        self.expect(exp, f"{flag} {what}")
        self.labels.append(f"{flag} {what} ({path})")
        self.hints.append(path.replace("{CASE}", ""))

    def apply_special_out(self) -> None:
        r = self.rng
        what = r.choice(["file", "under_file", "devnull", "empty_dir", "longname", "proc",
                         "nonempty_dir", "symlink_to_file"])
        if what == "file":
            self.files["outfile"] = b"keep me\n"
            self.watch["outfile"] = b"keep me\n"
            self.out = "{CASE}/outfile"
            self.expect("fail", "--out is a regular file")
        elif what == "under_file":
            self.files["outfile"] = b"keep me\n"
            self.watch["outfile"] = b"keep me\n"
            self.out = "{CASE}/outfile/sub"
            self.expect("fail", "--out under a regular file")
        elif what == "devnull":
            self.out = "/dev/null"
            self.expect("fail", "--out /dev/null")
        elif what == "empty_dir":
            self.files["out"] = ("dir",)
            self.out = "{CASE}/out"
        elif what == "nonempty_dir":
            self.files["out/other.txt"] = b"other\n"
            self.watch["out/other.txt"] = b"other\n"
            self.out = "{CASE}/out"
            self.expect("any", "--out a non-empty directory")
        elif what == "symlink_to_file":
            self.files["outfile"] = b"keep me\n"
            self.watch["outfile"] = b"keep me\n"
            self.files["outlink"] = ("symlink", "outfile")
            self.out = "{CASE}/outlink"
            self.expect("fail", "--out is a symlink to a regular file")
        elif what == "longname":
            self.out = "{CASE}/" + "o" * 300
            self.expect("fail", "--out name longer than NAME_MAX")
        else:
            self.out = "/proc/avoidlab-fuzz"
            self.expect("fail", "--out under /proc")
        self.labels.append(f"--out {what}")
        if self.cmd not in SIM_COMMANDS:   # config ignores --out
            self.cli_expect = [("any", w) if e == "fail" else (e, w) for e, w in self.cli_expect]

    # ---- compare plans
    def compare_plan(self) -> bytes:
        r = self.rng
        n = r.randint(1, 3)
        names = [f"v{i}" for i in range(n)]
        baseline = names[0]
        variants = []
        for nm in names:
            sets = {}
            if r.random() < 0.7:
                e = r.choice(self.ctx.keys["estimator.obstacles"].choices)
                sets["estimator.obstacles"] = e
                sets["estimator.destination"] = r.choice([e, "spherical_ekf"])
            if r.random() < 0.4:
                sets["guidance.law"] = r.choice(["dgg", "ngg"])
            if r.random() < 0.3:
                sets["estimator.propagator"] = r.choice(["rk4", "cvode", "discrete"])
            variants.append([nm, sets, []])
        mode = r.choice(["closed_loop", "open_loop"])
        extra = []
        seq = None
        if r.random() < 0.3:
            seq = {"enabled": "true", "batch": str(r.randint(1, 2)),
                   "max_runs": str(r.randint(2, 4)), "width": r.choice(["10.0", "50", "1e308"])}
        exp, why = "any", "compare plan"
        roll = r.random()
        if roll < 0.45:
            m = r.choice(["unknown_key", "world_key", "bad_value", "no_baseline", "dup_name",
                          "width0", "bad_mode", "bad_name", "missing_overlay", "runs_key",
                          "empty_set", "overlay_ok", "no_variants", "seq_batch0", "set_type"])
            why = "compare: " + m
            exp = "reject"
            v = r.choice(variants)
            if m == "unknown_key":
                extra.append((v[0], "colour = \"red\""))
            elif m == "world_key":
                v[1][r.choice(["scenario.safety_radius", "camera.m0", "sim.dt", "uav.acceleration_limit",
                               "process_noise.q_x", "sim.time_limit"])] = 7.0
            elif m == "bad_value":
                v[1]["estimator.q_range"] = r.choice([-1.0, "nan", "x", True])
            elif m == "no_baseline":
                baseline = r.choice(["nobody", "", names[0] + " "])
            elif m == "dup_name":
                variants.append([names[0], {}, []])
            elif m == "width0":
                seq = {"enabled": "true", "batch": "1", "max_runs": "2",
                       "width": r.choice(["0.0", "-1", "nan", "-0.0"])}
            elif m == "bad_mode":
                mode = r.choice(["closed-loop", "open", "", "OPEN_LOOP"])
            elif m == "bad_name":
                bad = r.choice(["..", ".", "../../esc", "a/b", "", "x" * 300, "a b", "\u00e9"])
                v[0] = bad
                if v is variants[0]:
                    baseline = bad
            elif m == "missing_overlay":
                v[2].append("missing.toml")
            elif m == "runs_key":
                # A value no base of a case has (runs <= 3, small seeds): a
                # variant may repeat the base's runs or seed, not change it.
                key = r.choice(["monte_carlo.runs", "monte_carlo.seed", "sim.belief"])
                v[1][key] = 7 if key == "monte_carlo.runs" else 999983
                v[1] = {k: ("truth" if k == "sim.belief" else x) for k, x in v[1].items()}
            elif m == "empty_set":
                exp = "any"
            elif m == "overlay_ok":
                self.files["in/variant_overlay.toml"] = b"[estimator]\na1 = 2.0\n"
                v[2].append("variant_overlay.toml")
                exp = "any"
            elif m == "no_variants":
                variants = []
            elif m == "seq_batch0":
                seq = {"enabled": "true", "batch": "0", "max_runs": "2", "width": "10.0"}
            elif m == "set_type":
                v[1]["guidance.law"] = 3
        if exp == "reject":
            self.expect("reject", why)
        else:
            self.expect("any", why)
        self.labels.append(why + f" ({len(variants)} variants, {mode})")
        self.compare_variants = [v[0] for v in variants]
        lines = ["", "[compare]", f"baseline = {json.dumps(baseline)}", f"mode = {json.dumps(mode)}"]
        if seq:
            lines.append("[compare.sequential]")
            lines += [f"{k} = {x}" for k, x in seq.items()]
        for nm, sets, ovs in variants:
            lines += ["", "[[compare.variant]]", f"name = {json.dumps(nm)}"]
            if sets:
                items = ", ".join(f"{json.dumps(k)} = {_toml_scalar(x)}" for k, x in sets.items())
                lines.append(f"set = {{ {items} }}")
            if ovs:
                lines.append(f"overlays = {json.dumps(ovs)}")
            for en, line in extra:
                if en == nm:
                    lines.append(line)
        return ("\n".join(lines) + "\n").encode()

    # ---- tune-specific mutations
    def tune_mutation(self) -> None:
        r = self.rng
        m, exp, sets = r.choice([
            ("unknown parameter", "reject", ['tuning.parameters=["estimator.q_rnage"]']),
            ("not tunable", "reject", ['tuning.parameters=["sim.dt"]']),
            ("does not apply", "reject", ['tuning.parameters=["estimator.cartesian.q_position"]',
                                         "estimator.obstacles=spherical_ekf",
                                         "estimator.destination=spherical_ekf"]),
            ("inverted bounds", "reject", ["tuning.bounds.estimator.a1.lo=5",
                                           "tuning.bounds.estimator.a1.hi=0.5"]),
            ("bounds leave range", "reject", ["tuning.bounds.estimator.delta.hi=1.2"]),
            ("log lo 0", "reject", ["tuning.bounds.estimator.q_range.lo=0"]),
            ("unknown algorithm", "reject", ["tuning.algorithm=LN_NOPE"]),
            ("gradient algorithm", "reject", ["tuning.algorithm=LD_LBFGS"]),
            ("mlsl without local", "reject", ["tuning.algorithm=G_MLSL_LDS"]),
            ("global infinite bounds", "reject", ["tuning.algorithm=GN_DIRECT_L",
                                                  "tuning.bounds.estimator.a2.hi=inf"]),
            ("starts > budget", "reject", ["tuning.starts=3", "tuning.max_evaluations=2"]),
            ("validation seed = seed", "reject", ["tuning.validation_seed=1"]),
            ("bad objective", "reject", ['tuning.objective="2 s1 + speed"']),
            ("search setting on searched key", "reject", ['tuning.search_settings=["estimator.a1=3"]']),
            ("bounds.low", "reject", ["tuning.bounds.estimator.a1.low=3"]),
            ("bounds.step", "reject", ["tuning.bounds.estimator.a1.step=3"]),
            ("algorithm ok", "any", [f"tuning.algorithm={r.choice(NLOPT_OK)}"]),
            ("mlsl with local", "any", ["tuning.algorithm=G_MLSL_LDS", "tuning.local_algorithm=LN_BOBYQA"]),
            ("rk4 search", "any", ['tuning.search_settings=["estimator.propagator=rk4"]']),
            ("update_every", "any", ['tuning.parameters=["default", "track.update_every"]']),
            ("max_time tiny", "any", ["tuning.max_time=5e-324"]),
            ("objective terms", "any", ['tuning.objective="s1 + s5_ob1 + miss + timeout_rate"']),
            ("starts 2", "any", ["tuning.starts=2"]),
            ("bounds override", "any", ["tuning.bounds.estimator.a1.lo=0.01",
                                        "tuning.bounds.estimator.a1.hi=10"]),
        ])
        if m == "validation seed = seed":
            self.seed_flag = "1"
        for s in sets:
            self.sets.append(s)
            self.layers_src.append(("set", s))
            self.touched.add(s.split("=")[0])
        self.expect(exp, "tune: " + m)
        self.labels.append("tune: " + m)

    # ---- the case
    def build(self) -> Case:
        r = self.rng
        family = r.choices(["config", "extreme", "combo", "cli", "special_file", "special_out"],
                           [38, 14, 10, 26, 7, 5])[0]
        if family == "cli":
            self.cmd = r.choices(SUBCOMMANDS + ["unknown"], [14, 30, 8, 10, 8, 10, 5, 8])[0]
        elif family == "extreme":
            self.cmd = r.choices(SIM_COMMANDS, [25, 50, 8, 7, 10])[0]
        else:
            self.cmd = r.choices(CONFIG_COMMANDS, [15, 40, 8, 11, 10, 16])[0]
        if self.cmd == "unknown":
            return self.unknown_subcommand()
        if self.cmd == "estimators":
            return self.estimators_case()
        if family == "config":
            self.apply_config_mutation(r.choice([1, 1, 1, 2, 2, 3]))
        elif family == "combo":
            self.apply_combo()
        elif family == "extreme":
            self.apply_extremes()
        elif family == "cli":
            for _ in range(r.choice([1, 1, 1, 2])):
                self.apply_cli_mutation()
        elif family == "special_file":
            self.apply_special_file()
        else:
            self.apply_special_out()
        if self.cmd == "tune" and family != "special_file" and r.random() < 0.35:
            self.tune_mutation()
        return self.finish()

    def unknown_subcommand(self) -> Case:
        r = self.rng
        tok = r.choice([self.typo(r.choice(SUBCOMMANDS)), "bogus", "", "MC", "mc ", "-mc",
                        "help", "runs", "Run", "\u00e9", "x" * 5000, "mc=1", "0"])
        args = [tok, "--quiet", "--out", "{CASE}/out"]
        exp = "reject"
        self.hints.append(tok)
        return Case(self.index, self.seed, "unknown", args, {}, exp, [f"unknown subcommand {short(tok)}"],
                    None, "{CASE}/out", {}, [f"subcommand {short(tok, 30)}"], self.hints)

    def estimators_case(self) -> Case:
        r = self.rng
        extra = r.choice([[], [], ["--help"], ["--runs", "1"], ["--quiet"], ["x"], ["--config", "/dev/null"]])
        exp = "accept" if not extra or extra == ["--help"] else "reject"
        self.hints += [e for e in extra if e.startswith("-")] + extra
        return Case(self.index, self.seed, "estimators", ["estimators", *extra], {}, exp,
                    [f"estimators {' '.join(extra)}"], None, None, {}, [f"estimators {extra}"],
                    self.hints, help=extra == ["--help"])

    def finish(self) -> Case:
        r = self.rng
        cmd = self.cmd
        if cmd == "compare":
            plan = self.compare_plan()
            base = self.files.get("in/config.toml") if self.config_file == "{CASE}/in/config.toml" else None
            if isinstance(base, bytes):
                self.files["in/config.toml"] = base + plan
            elif self.config_file is None:
                self.files["in/plan.toml"] = b"[monte_carlo]\nruns = 2\n" + plan
                self.config_file = "{CASE}/in/plan.toml"
                self.layers_src.insert(0, ("file", "in/plan.toml"))
        # Layers for the reference classification.
        lay = Layers(self.ctx, cmd)
        pre_files = [s for s in self.layers_src if s[0] == "file"]
        set_src = [s for s in self.layers_src if s[0] == "set"]
        for _, rel in pre_files:
            data = self.files[rel]
            if isinstance(data, bytes):
                lay.add_toml(data, rel)
        for _, t in set_src:
            lay.add_set(t)
        if self.estimator_flag is not None:
            est = self.estimator_flag
            if est not in self.ctx.keys["estimator.obstacles"].choices:
                lay.invalid.append(f"--estimator {est!r}")
            else:
                if {"estimator.obstacles", "estimator.destination"} & set(lay.history):
                    lay.unsure.append("--estimator and --set of the same keys")
                lay.add_value("estimator.obstacles", est)
                lay.add_value("estimator.destination", est)
        # Guards: cheap runs, small tune budgets, short flights when costly.
        runs = None
        if cmd in SIM_COMMANDS and not self.runs_mutated:
            if "monte_carlo.runs" not in self.touched:
                smoother = "batch_smoother" in (lay.final("estimator.obstacles"),
                                                lay.final("estimator.destination"))
                runs = r.randint(1, 2 if smoother or cmd == "compare" else RUNS_CAP)
                self.runs_flag = str(runs)
        if self.runs_flag is not None:
            if re.fullmatch(r"[1-9][0-9]*", self.runs_flag) and int(self.runs_flag) <= 100000000:
                lay.add_value("monte_carlo.runs", int(self.runs_flag))
                runs = int(self.runs_flag)
        elif cmd in SIM_COMMANDS and "monte_carlo.runs" in self.touched:
            v = lay.final("monte_carlo.runs")
            runs = v if isinstance(v, int) else None
        if cmd == "run":
            runs = 1
        if self.seed_flag is None and r.random() < 0.3:
            self.seed_flag = str(r.randint(0, 1000))
        if self.seed_flag is not None and re.fullmatch(r"0|[1-9][0-9]*", self.seed_flag):
            if int(self.seed_flag) <= 9007199254740991:
                lay.add_value("monte_carlo.seed", int(self.seed_flag))
        if self.threads_flag is None and "monte_carlo.threads" not in self.touched and r.random() < 0.5:
            self.threads_flag = str(r.choice([1, 1, 2]))
        if self.threads_flag is not None and re.fullmatch(r"0|[1-9][0-9]*", self.threads_flag):
            if int(self.threads_flag) <= 1024:
                lay.add_value("monte_carlo.threads", int(self.threads_flag))
        if cmd == "tune":
            for k, v in TUNE_BUDGET.items():
                if k not in self.touched:
                    self.guard_sets.append(f"{k}={v}")
                    lay.add_value(k, int(v))
        if cmd in SIM_COMMANDS:
            self.flight_guard(lay)
        verdict, reasons = lay.verdict()
        # The expectation: CLI expectations combined with the config verdict.
        exps = [e for e, _ in self.cli_expect]
        why = [w for _, w in self.cli_expect] + reasons
        if "fail" in exps:
            expect = "fail"
        elif "reject" in exps or verdict == "reject":
            expect = "reject"
        elif "any" in exps or verdict == "any" or self.trailing:
            expect = "any"
        else:
            expect = "accept"
        if cmd in ("tune", "compare") and expect == "accept":
            expect = "any"
        if self.trailing:
            expect = "reject" if expect != "fail" else "fail"
        # The command line.
        args: list = [cmd]
        if self.config_file is not None:
            args += ["--config", self.config_file]
        for o in self.overlay_args:
            args += ["--overlay", o]
        for s in self.guard_sets + self.sets:
            args += ["--set", s]
        if self.estimator_flag is not None:
            args += ["--estimator", self.estimator_flag]
        if self.runs_flag is not None:
            args += ["--runs", self.runs_flag]
        if self.seed_flag is not None:
            args += ["--seed", self.seed_flag]
        if self.threads_flag is not None:
            args += ["--threads", self.threads_flag]
        if cmd == "reproduce" and not self.tables_set:
            self.tables = sorted(r.sample([2, 3, 4], r.choice([1, 1, 2])))
            args += ["--tables", ",".join(map(str, self.tables))]
        if cmd == "run" and r.random() < 0.5 and "--run-index" not in self.flags:
            args += ["--run-index", str(r.randint(0, 20))]
        args += self.flags
        if self.quiet:
            args.append("--quiet")
        if self.out_flag and self.out is not None:
            args += ["--out", self.out]
        args += self.trailing
        args = [_fit_arg(x) for x in args]
        out = self.out
        if not self.out_flag:
            # A repeated --out left alone is then the only one given.
            out = "{CASE}/out2" if "{CASE}/out2" in self.flags else None
        if cmd == "reproduce" and self.tables is None and expect in ("accept", "any"):
            self.tables = [2, 3, 4]
        for a in args:
            if isinstance(a, str) and a.startswith("-"):
                self.hints.append(a.split("=")[0])
        self.hints += [p for p in (self.config_file, *self.overlay_args) if p]
        if self.tune_list:
            # --list prints the space and exits: only the generic config
            # verdict applies, not the search's own checks.
            cmd, runs = "tune --list", None
            if verdict != "reject" and not [e for e, w in self.cli_expect
                                            if e in ("reject", "fail") and not w.startswith("tune:")]:
                expect = "any"
        return Case(self.index, self.seed, cmd, args, self.files, expect, why, runs, out,
                    self.watch, self.labels, self.hints, tables=self.tables,
                    compare_variants=self.compare_variants, extra_out=self.extra_out,
                    check_dump=(cmd == "config" and not self.config_keys))

    def flight_guard(self, lay: Layers) -> None:
        """Short flights where a valid config would be slow (smoother, tiny dt).

        The time limit must stay above track.prerun_duration (a cross-check),
        so a tiny dt also gets a short pre-run."""
        dt = lay.final("sim.dt")
        smoother_keys = [p for p in lay.history if p.startswith("estimator.smoother.")]
        smoother = "batch_smoother" in (lay.final("estimator.obstacles"),
                                        lay.final("estimator.destination"))
        prerun = lay.final("track.prerun_duration")
        limit = None
        if smoother or self.cmd == "compare":   # compare variants may use the smoother
            limit = (5.0 if smoother_keys else 10.0)
            if isinstance(prerun, (int, float)) and not isinstance(prerun, bool):
                limit += prerun
        tiny_dt = isinstance(dt, (int, float)) and 0 < dt < 0.005
        if tiny_dt:
            limit = min(limit or math.inf, max(20000 * dt, 5e-324))
        if limit is None or not (isinstance(prerun, (int, float)) and prerun < 1e6):
            return
        if prerun >= limit:
            if "track.prerun_duration" in self.touched or not tiny_dt:
                return
            pr = limit / 2
            self.guard_sets.append(f"track.prerun_duration={fmt_float(pr)}")
            lay.add_value("track.prerun_duration", pr)
        tl = lay.final("sim.time_limit")
        if "sim.time_limit" in self.touched:
            if isinstance(tl, (int, float)) and tl > limit:
                # A valid time limit is capped, like --runs.
                self.sets.append(f"sim.time_limit={fmt_float(limit)}")
                lay.add_value("sim.time_limit", limit)
                lay.unsure.append("sim.time_limit capped by the flight guard")
                self.labels.append("(time limit capped)")
            return
        self.guard_sets.append(f"sim.time_limit={fmt_float(limit)}")
        lay.add_value("sim.time_limit", limit)


def _fit_arg(a):
    """One argv string stays below Linux's MAX_ARG_STRLEN."""
    b = a.encode("utf-8") if isinstance(a, str) else a
    if len(b) <= MAX_ARG:
        return a
    b = b[:MAX_ARG]
    return b.decode("utf-8", "ignore") if isinstance(a, str) else b


def _utf8(b: bytes) -> bool:
    try:
        b.decode("utf-8")
        return True
    except UnicodeDecodeError:
        return False


def _toml_scalar(x) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, str):
        return x if x == "nan" else json.dumps(x)
    return fmt_float(x) if isinstance(x, float) else str(x)


def make_case(ctx: Ctx, seed: int, index: int) -> Case:
    return Builder(ctx, seed, index).build()


# --------------------------------------------------------------------------
# Running one case and the oracle.

@dataclasses.dataclass
class Result:
    index: int
    outcome: str               # ok bad_input failure crash hang bad_exit
    rc: int | None
    seconds: float
    findings: list             # [(kind, detail)]
    stderr_head: str
    stdout_head: str
    command: str
    labels: list
    expect: str
    cmd: str


def write_files(case_dir: str, files: dict, rng_seed: str) -> None:
    os.makedirs(os.path.join(case_dir, "in"), exist_ok=True)
    os.makedirs(os.path.join(case_dir, "cwd"), exist_ok=True)
    for rel, data in files.items():
        p = os.path.join(case_dir, rel)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        if isinstance(data, bytes):
            with open(p, "wb") as f:
                f.write(data)
        elif data[0] == "dir":
            os.makedirs(p, exist_ok=True)
        elif data[0] == "fifo":
            os.mkfifo(p)
        elif data[0] == "symlink":
            os.symlink(data[1], p)
        elif data[0] == "huge":
            _, kind, n = data
            with open(p, "wb") as f:
                if kind == "comment":
                    line = b"# " + b"c" * 97 + b"\n"
                    f.write(b"[sim]\ndt = 0.02\n")
                    f.write(line * (n // len(line)))
                    f.write(b"#" * (n - f.tell() - 1) + b"\n" if n > f.tell() + 1 else b"")
                elif kind == "garbage":
                    r = random.Random(rng_seed)
                    f.write(bytes(r.getrandbits(8) for _ in range(1 << 16)) * (n >> 16))
                else:
                    f.write(b"[sim]\ndt = \"" + b"7" * n + b"\"\n")


def tree(root: str) -> dict[str, tuple]:
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for n in dirnames + filenames:
            p = os.path.join(dirpath, n)
            try:
                st = os.lstat(p)
                out[os.path.relpath(p, root)] = (st.st_mode, st.st_size)
            except OSError:
                pass
    return out


def quote(a) -> str:
    if isinstance(a, bytes):
        return "$'" + "".join(chr(c) if 32 <= c < 127 and c not in (39, 92) else f"\\x{c:02x}"
                              for c in a) + "'"
    if all(32 <= ord(c) < 127 for c in a):
        return shlex.quote(a)
    return quote(a.encode("utf-8"))


def render_command(binary: str, args: list, case_dir: str | None = None, limit=400) -> str:
    parts = [binary]
    for a in args:
        if isinstance(a, str):
            a = a.replace("{CASE}", case_dir) if case_dir else a.replace("{CASE}", "$CASE")
        else:
            a = a.replace(b"{CASE}", (case_dir or "$CASE").encode())
        q = quote(a)
        if limit and len(q) > limit:
            q = q[:limit // 2] + f"...<{len(q)} chars>"
        parts.append(q)
    return " ".join(parts)


JSON_CONST_ERR = "JSON constant"


def _reject_constant(name):
    raise ValueError(f"{JSON_CONST_ERR} {name}")


def check_json(path: str, findings: list, rel: str) -> None:
    try:
        with open(path, "rb") as f:
            data = f.read()
        docs = data.splitlines() if path.endswith(".jsonl") else [data]
        for i, d in enumerate(docs):
            if path.endswith(".jsonl") and not d.strip():
                continue
            try:
                json.loads(d, parse_constant=_reject_constant)
            except ValueError as e:
                if JSON_CONST_ERR in str(e):
                    findings.append(("json_nan", f"{rel}: {str(e)[len(JSON_CONST_ERR) + 1:]} token"
                                     + (f" (line {i + 1})" if len(docs) > 1 else "")))
                    return
                findings.append(("bad_json", f"{rel}: {str(e)[:100]}"))
                return
    except OSError as e:
        findings.append(("bad_json", f"{rel}: {e}"))


def csv_rows(path: str) -> int:
    with open(path, "rb") as f:
        return max(0, sum(1 for line in f if line.strip()) - 1)


REQUIRED = {
    "mc": ["runs.csv", "summary.json", "manifest.json"],
    "run": ["trace.csv", "runs.csv", "summary.json", "manifest.json"],
    "reproduce": ["tables.txt", "summary.json", "manifest.json"],
    "tune": ["tuned.toml", "report.md", "summary.json", "journal.jsonl", "manifest.json",
             "validation/untuned/runs.csv", "validation/tuned/runs.csv"],
    "compare": ["report.md", "summary.json", "manifest.json", "bands.csv", "paired.csv",
                "gap.csv", "estimation.csv", "daa.csv"],
}
STUDIES = {2: ["table2_dgg", "table2_ngg"], 3: ["table3_dgg"], 4: ["table4_ngg"]}
ERROR_LINE = "avoidlab: error:"


def names_something(line: str, case: Case, ctx: Ctx, case_dir: str) -> bool:
    # Cut first: the patterns below are quadratic on one long word.
    body = line[len(ERROR_LINE):].replace(case_dir, "")[:1000]
    if re.search(r"(/[^\s:]*|[^\s:]+\.toml|--set [^\s:]+):\d+", body):
        return True
    for k in ctx.keys:
        if k in body:
            return True
    for s in ctx.sections:
        if re.search(rf"(^|[^\w.]){re.escape(s)}(\.|\[|:|\s|'|$)", body):
            return True
    for f in FLAGS:
        if re.search(rf"{re.escape(f)}(\W|$)", body):
            return True
    for h in case.hints:
        h = h.replace("{CASE}", "")
        if (len(h) >= 2 and h[:120] in body) or (h and (h + ":" in body or
                                                       body.rstrip().endswith(" " + h))):
            return True
        if h.startswith("-") and h.split("=")[0] in body and len(h.split("=")[0]) >= 2:
            return True
    if case.cmd == "unknown" and re.search(r"subcommand", body):
        return True
    return False


def run_case(ctx: Ctx, case: Case, root: str, timeout: float,
             keep: bool) -> tuple[Result, str]:
    case_dir = tempfile.mkdtemp(prefix=f"case{case.index}-", dir=root)
    findings: list = []
    try:
        write_files(case_dir, case.files, f"{case.seed}:{case.index}:huge")
    except OSError as e:
        raise RuntimeError(f"case {case.index}: cannot write inputs: {e}")
    before = tree(case_dir)
    args = [a.replace("{CASE}", case_dir) if isinstance(a, str) else a.replace(b"{CASE}", case_dir.encode())
            for a in case.args]
    cwd = os.path.join(case_dir, "cwd")
    out_dir = (case.out.replace("{CASE}", case_dir) if case.out is not None
               else os.path.join(cwd, "results", case.cmd.split()[0]))
    allowed_dirs = [out_dir] + [d.replace("{CASE}", case_dir) for d in (case.extra_out or [])]
    # The study database beside --out (docs/outputs.md), with SQLite's
    # write-ahead log and shared-memory files while it is open.
    database = os.path.join(os.path.dirname(os.path.normpath(out_dir)), "avoidlab.sqlite")
    allowed_dirs += [database + suffix for suffix in ("", "-wal", "-shm", "-journal")]

    t0 = time.monotonic()
    rc = None
    with open(os.path.join(case_dir, ".stdout"), "wb") as so, \
         open(os.path.join(case_dir, ".stderr"), "wb") as se:
        p = subprocess.Popen([ctx.binary, *args], cwd=cwd, stdin=subprocess.DEVNULL,
                             stdout=so, stderr=se, start_new_session=True)
        try:
            rc = p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            p.wait()
            rc = None
    seconds = time.monotonic() - t0
    stdout = _head(os.path.join(case_dir, ".stdout"))
    stderr = _head(os.path.join(case_dir, ".stderr"))
    stderr_shown = stderr[:4000].replace(case_dir, "$CASE")
    after = tree(case_dir)
    new = [p for p in after if p not in before and p not in (".stdout", ".stderr")]

    # Outcome class.
    if rc is None:
        outcome = "hang"
        findings.append(("hang", f"no exit within {timeout:g} s"))
    elif rc < 0 or rc in CRASH_CODES:
        sig = -rc if rc < 0 else CRASH_CODES[rc]
        outcome = "crash"
        findings.append((f"crash:{signal.Signals(sig).name}", f"exit {rc}"))
    elif rc == 0:
        outcome = "ok"
    elif rc == 1:
        outcome = "failure"
    elif rc == 2:
        outcome = "bad_input"
    else:
        outcome = "bad_exit"
        findings.append(("bad_exit", f"exit status {rc}"))
    for pat in ("runtime error:", "AddressSanitizer", "LeakSanitizer", "UndefinedBehaviorSanitizer"):
        if pat in stderr:
            findings.append(("sanitizer", pat))
            break
    err_lines = [l for l in stderr.splitlines() if l.startswith(ERROR_LINE)]

    # Expectation.
    if rc is not None and outcome in ("ok", "failure", "bad_input"):
        if case.expect == "reject" and rc != 2:
            findings.append(("expected_exit2", f"exit {rc}; " + "; ".join(case.why[:2])))
        elif case.expect == "fail" and rc == 0:
            findings.append(("expected_failure", f"exit 0; " + "; ".join(case.why[:2])))
        elif case.expect == "accept" and rc != 0:
            findings.append(("expected_exit0", f"exit {rc}"))

    # Exit 2: an error line naming the culprit, and no output at all.
    if rc == 2:
        if not err_lines:
            findings.append(("exit2_no_error_line", "no line starting 'avoidlab: error:'"))
        elif not any(names_something(l, case, ctx, case_dir) for l in err_lines):
            findings.append(("exit2_unnamed", "the error names no key, flag or file:line"))
        left = [p for p in new]
        if left:
            findings.append(("exit2_left_output", ", ".join(sorted(left)[:4])))
    if rc == 1 and not stderr.strip():
        findings.append(("exit1_silent", "exit 1 with an empty stderr"))

    # Nothing outside --out, nothing left as .tmp, inputs unchanged.
    outside = [p for p in new if not any(_under(os.path.join(case_dir, p), d)
                                         or _under(d, os.path.join(case_dir, p)) for d in allowed_dirs)]
    if outside and rc != 2:
        findings.append(("wrote_outside_out", ", ".join(sorted(outside)[:4])))
    tmps = [p for p in after if p.endswith(".tmp")]
    if tmps:
        findings.append(("tmp_left", ", ".join(sorted(tmps)[:4])))
    for rel, content in case.watch.items():
        try:
            with open(os.path.join(case_dir, rel), "rb") as f:
                if f.read() != content:
                    findings.append(("input_modified", rel))
        except OSError:
            findings.append(("input_modified", f"{rel} removed"))

    # Exit 0: the complete output set.
    if rc == 0:
        check_outputs(ctx, case, case_dir, out_dir, stdout, findings, timeout)
    # JSON anywhere under the output directory must parse (any exit).
    for d in allowed_dirs:
        if os.path.isdir(d) and not os.path.islink(d):
            for dirpath, _, fns in os.walk(d):
                for n in fns:
                    if n.endswith((".json", ".jsonl")) and rc != 0:
                        check_json(os.path.join(dirpath, n), findings,
                                   os.path.relpath(os.path.join(dirpath, n), case_dir))

    res = Result(case.index, outcome, rc, seconds, findings, stderr_shown, stdout[:600],
                 render_command(ctx.binary, case.args), case.labels, case.expect, case.cmd)
    if not keep:
        shutil.rmtree(case_dir, ignore_errors=True)
    return res, case_dir


def _under(p: str, d: str) -> bool:
    p, d = os.path.normpath(p), os.path.normpath(d)
    return p == d or p.startswith(d + os.sep)


def _head(path: str, n: int = 65536) -> str:
    try:
        with open(path, "rb") as f:
            return f.read(n).decode("utf-8", "replace")
    except OSError:
        return ""


def check_outputs(ctx: Ctx, case: Case, case_dir: str, out_dir: str, stdout: str,
                  findings: list, timeout: float) -> None:
    cmd = case.cmd
    if cmd in ("config", "estimators", "tune --list") or case.help:
        if not stdout.strip():
            findings.append(("empty_stdout", f"{cmd} printed nothing"))
        if case.check_dump and stdout.strip():
            # The whole dump, not the 64 KiB head kept for the report.
            full = _head(os.path.join(case_dir, ".stdout"), MAX_CONFIG_BYTES)
            check_dump(ctx, case_dir, full, findings, timeout)
        return
    if cmd not in REQUIRED:
        findings.append(("unexpected_exit0", f"{cmd} exited 0"))
        return
    rel = lambda p: os.path.relpath(p, case_dir)  # noqa: E731
    missing = [_missing(out_dir, f) for f in REQUIRED[cmd] if not _nonempty(os.path.join(out_dir, f))]
    studies = []
    if cmd == "reproduce":
        for t in case.tables or []:
            for s in STUDIES[t]:
                studies.append(s)
                missing += [_missing(out_dir, f"{s}/{f}") for f in REQUIRED["mc"]
                            if not _nonempty(os.path.join(out_dir, s, f))]
    if cmd == "compare":
        for v in case.compare_variants or []:
            if not _nonempty(os.path.join(out_dir, "variants", v, "runs.csv")):
                missing.append(_missing(out_dir, f"variants/{v}/runs.csv"))
    if missing:
        findings.append(("missing_output", ", ".join(missing[:5])))
    for dirpath, _, fns in os.walk(out_dir):
        for n in fns:
            p = os.path.join(dirpath, n)
            if n == "runs.partial.csv":
                findings.append(("partial_left", rel(p)))
            elif n.endswith((".json", ".jsonl")):
                check_json(p, findings, rel(p))
            elif n.endswith(".toml"):
                try:
                    with open(p, "rb") as f:
                        tomllib.load(f)
                except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
                    findings.append(("bad_toml", f"{rel(p)}: {str(e)[:80]}"))
    if case.runs is not None:
        csvs = []
        if cmd in ("mc", "run"):
            csvs = [os.path.join(out_dir, "runs.csv")]
        elif cmd == "reproduce":
            csvs = [os.path.join(out_dir, s, "runs.csv") for s in studies]
        want = 1 if cmd == "run" else case.runs
        for c in csvs:
            if os.path.isfile(c):
                n = csv_rows(c)
                if n != want:
                    findings.append(("run_count", f"{rel(c)}: {n} rows, expected {want}"))


def check_dump(ctx: Ctx, case_dir: str, stdout: str, findings: list, timeout: float) -> None:
    """`config --dump` is TOML that feeds back in to the same dump."""
    try:
        tomllib.loads(stdout)
    except tomllib.TOMLDecodeError as e:
        findings.append(("dump_not_toml", str(e)[:100]))
        return
    p = os.path.join(case_dir, "in", "dumped.toml")
    with open(p, "w") as f:
        f.write(stdout)
    try:
        q = subprocess.run([ctx.binary, "config", "--config", p], capture_output=True,
                           timeout=timeout, cwd=os.path.join(case_dir, "cwd"))
    except subprocess.TimeoutExpired:
        findings.append(("dump_roundtrip", "config --config DUMP hung"))
        return
    if q.returncode != 0:
        line = q.stderr.decode("utf-8", "replace").strip().splitlines()[:1]
        findings.append(("dump_roundtrip", f"the dump does not load back (exit {q.returncode}): "
                         f"{line[0][:120] if line else ''}"))
    elif q.stdout.decode("utf-8", "replace") != stdout:
        a, b = stdout.splitlines(), q.stdout.decode("utf-8", "replace").splitlines()
        i = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
        findings.append(("dump_roundtrip", f"the dump of the dump differs: {a[i] if i < len(a) else ''!r}"
                         f" -> {b[i] if i < len(b) else ''!r}"))


def _missing(out_dir: str, rel: str) -> str:
    return rel + (" (0 bytes)" if os.path.isfile(os.path.join(out_dir, rel)) else " (absent)")


def _nonempty(p: str) -> bool:
    try:
        return os.path.isfile(p) and os.path.getsize(p) > 0
    except OSError:
        return False


# --------------------------------------------------------------------------
# Driver and report.

def signature(res: Result, kind: str) -> str:
    line = next((l for l in res.stderr_head.splitlines() if l.strip()), "")[:300]
    if not line:
        line = "(" + "; ".join(res.labels)[:160] + ")"
    return line[:200]


SEVERITY = ["crash", "hang", "bad_exit", "sanitizer", "json_nan", "bad_json", "tmp_left",
            "partial_left", "missing_output", "run_count", "wrote_outside_out", "input_modified",
            "expected_exit0", "expected_exit2", "expected_failure", "exit2_left_output"]


def _severity(kind: str) -> int:
    base = kind.split(":")[0]
    return SEVERITY.index(base) if base in SEVERITY else len(SEVERITY)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("binary", help="the avoidlab binary")
    ap.add_argument("--cases", type=int, default=200, help="number of cases (default 200)")
    ap.add_argument("--start", type=int, default=0, help="first case index (default 0)")
    ap.add_argument("--seed", type=int, default=20240601, help="seed (default 20240601)")
    ap.add_argument("-j", "--jobs", type=int, default=2, help="parallel workers (default 2)")
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds per case (default 30)")
    ap.add_argument("--report", action="store_true",
                    help="full report: counts, findings per kind with the first 20 reproducers")
    ap.add_argument("--only", help="comma-separated case indices to run (with --seed)")
    ap.add_argument("--verbose", action="store_true",
                    help="print each case's command, files, expectation and output; keep its directory")
    ap.add_argument("--dry-run", action="store_true", help="print the cases without running them")
    ap.add_argument("--keep", action="store_true", help="keep every case directory")
    ap.add_argument("--mem-limit-mb", type=int, default=4096,
                    help="RLIMIT_AS of each run in MiB, 0 = none (default 4096)")
    ap.add_argument("--save", help="write one JSON line per case result to this file")
    ap.add_argument("--tmp", help="directory for the case directories (default: a new one in $TMPDIR)")
    a = ap.parse_args(argv)

    binary = os.path.abspath(a.binary)
    # Limits of every run, inherited (a preexec_fn is not safe with threads).
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    if a.mem_limit_mb:
        resource.setrlimit(resource.RLIMIT_AS, (a.mem_limit_mb << 20, a.mem_limit_mb << 20))
    if not os.access(binary, os.X_OK):
        print(f"fuzz_cli: {binary}: not an executable", file=sys.stderr)
        return 2
    ctx = Ctx.load(binary)
    if a.only:
        indices = [int(x) for x in a.only.split(",") if x.strip()]
    else:
        indices = list(range(a.start, a.start + a.cases))
    cases = [make_case(ctx, a.seed, i) for i in indices]
    me = os.path.relpath(os.path.abspath(__file__))
    if me.startswith(".."):
        me = os.path.abspath(__file__)

    if a.dry_run:
        for c in cases:
            print(f"#{c.index} [{c.expect}] {'; '.join(c.labels)[:200]}\n  "
                  f"{render_command(binary, c.args)}")
        return 0

    root = a.tmp or tempfile.mkdtemp(prefix="avoidlab-fuzz-")
    os.makedirs(root, exist_ok=True)
    keep = a.keep or a.verbose
    results: list[Result] = []
    lock = threading.Lock()
    t0 = time.monotonic()
    done = [0]
    save = open(a.save, "w") if a.save else None

    def one(c: Case):
        res, case_dir = run_case(ctx, c, root, a.timeout, keep)
        with lock:
            results.append(res)
            done[0] += 1
            if save:
                save.write(json.dumps(dataclasses.asdict(res)) + "\n")
            if a.verbose:
                print_verbose(ctx, c, res, case_dir)
            elif not a.report and len(cases) >= 50 and done[0] % max(1, len(cases) // 10) == 0:
                print(f"  {done[0]}/{len(cases)} cases, {time.monotonic() - t0:.0f} s",
                      file=sys.stderr, flush=True)
        return res

    with concurrent.futures.ThreadPoolExecutor(max(1, a.jobs)) as ex:
        list(ex.map(one, cases))
    if save:
        save.close()
    wall = time.monotonic() - t0
    if not keep and not a.tmp:
        shutil.rmtree(root, ignore_errors=True)
    results.sort(key=lambda r: r.index)
    return report(results, a, me, wall, binary)


def print_verbose(ctx: Ctx, c: Case, res: Result, case_dir: str) -> None:
    print(f"=== case {c.index} (seed {c.seed}): {c.cmd}, expect {c.expect}")
    for lab in c.labels:
        print(f"  mutation: {lab}")
    for w in c.why[:6]:
        print(f"  because:  {w}")
    print(f"  case directory (kept): {case_dir}")
    print(f"  command: cd {case_dir}/cwd && {render_command(ctx.binary, c.args, case_dir, limit=0)}")
    for rel, data in c.files.items():
        if isinstance(data, bytes):
            shown = data[:600].decode("utf-8", "backslashreplace")
            print(f"  file {rel} ({len(data)} bytes){':' if shown else ''}")
            for line in shown.splitlines()[:25]:
                print(f"    | {line[:160]}")
        else:
            print(f"  file {rel}: {data[0]} {data[1:] if len(data) > 1 else ''}")
    print(f"  -> {res.outcome} (exit {res.rc}) in {res.seconds:.2f} s")
    for line in res.stderr_head.splitlines()[:8]:
        print(f"  stderr| {line[:200]}")
    for k, d in res.findings:
        print(f"  FINDING {k}: {d}")


def report(results: list, a, me: str, wall: float, binary: str) -> int:
    outcomes: dict[str, int] = {}
    kinds: dict[str, list] = {}
    distinct: dict[tuple, list] = {}
    for r in results:
        outcomes[r.outcome] = outcomes.get(r.outcome, 0) + 1
        for kind, detail in r.findings:
            kinds.setdefault(kind, []).append((r, detail))
            distinct.setdefault((kind, signature(r, kind)), []).append((r, detail))
    n_find = sum(1 for r in results if r.findings)
    slow = sorted(results, key=lambda r: -r.seconds)[:3]
    print(f"fuzz_cli: {len(results)} cases (seed {a.seed}) in {wall:.1f} s; "
          + ", ".join(f"{k} {outcomes.get(k, 0)}" for k in
                      ("ok", "bad_input", "failure", "crash", "hang", "bad_exit"))
          + f"; {n_find} cases with findings")
    if kinds:
        print("findings per kind: " + ", ".join(f"{k} {len(v)}" for k, v in sorted(kinds.items())))
    if a.report:
        print("slowest: " + ", ".join(f"#{r.index} {r.seconds:.1f} s" for r in slow))
        for kind, lst in sorted(kinds.items()):
            print(f"\n== {kind}: {len(lst)}")
            for r, detail in lst[:20]:
                print(f"  #{r.index} [{r.cmd}] {detail[:160]}\n"
                      f"    {r.command}\n"
                      f"    python3 {me} {binary} --seed {a.seed} --only {r.index} --verbose")
    if distinct:
        print(f"\ndistinct findings (kind | first stderr line | cases | one reproducer): {len(distinct)}")
        per_kind: dict[str, int] = {}
        for (kind, sig), lst in sorted(distinct.items(),
                                       key=lambda x: (_severity(x[0][0]), x[0][0], -len(x[1]))):
            per_kind[kind] = per_kind.get(kind, 0) + 1
            if per_kind[kind] <= 12:
                r, detail = lst[0]
                print(f"- {kind} | {sig} | {len(lst)} | #{r.index}: {r.command}")
        for kind, n in per_kind.items():
            if n > 12:
                print(f"  ({kind}: {n - 12} more distinct lines; --report lists the cases)")
        print(f"reproduce one case: python3 {me} {binary} --seed {a.seed} --only INDEX --verbose")
    return 1 if n_find else 0


if __name__ == "__main__":
    sys.exit(main())

"""The compiler driver: read, parse (any dialect), follow imports, link, type-check, lower.

>>> r = compile_text('const A = 1\\npred p = A > 2 && bogus\\n', "demo.stp")
>>> [(d.code, str(d.span), d.message) for d in r.diagnostics]
[('E101', 'demo.stp:2:19', 'unknown name `bogus`')]

Imports are relative paths (``import "tactics.stp"``; ``.stp`` may be left off) or
prelude names (:data:`PRELUDES`), shipped as package data in ``stp/lang/prelude``.
A file imported twice is loaded once; an import cycle is ``E021``.

What is derived from shipped files (the parsed preludes) is cached as JSON keyed
by the SHA-256 of their text and of the parser's own sources, in
``$STP_CACHE_DIR`` (else ``$XDG_CACHE_HOME/stp``, else ``~/.cache/stp``). An
unwritable or corrupt cache is ignored; ``STP_NO_CACHE=1`` turns it off.
Compilations can also share the modules they parse through a :class:`ModuleStore`
(``stp lint`` passes one to every file it compiles): the IR is immutable, so a
vocabulary or a file imported by several playbooks is parsed once per run.
Nothing heavy is imported here: no numpy, z3, scipy or matplotlib.
"""

from __future__ import annotations

import gc
import hashlib
import importlib
import json
import os
import re
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from stp.diagnostics import Diagnostic, Severity, Span, has_errors
from stp.lang import ir
from stp.lang.frontends.dialects import DIALECTS, FRONT_ENDS, detect, is_playbook_file
from stp.lang.ir.program import Program, link
from stp.lang.source import read_source
from stp.lang.typecheck._types import suggest
from stp.lang.typecheck.check import check_program, lower_module

if TYPE_CHECKING:
    from stp.lang.ir.resolve import Resolved

__all__ = ["CompileResult", "compile_file", "compile_text", "parse_source", "PRELUDES", "PRELUDE_DIR",
           "prelude_path", "cache_dir", "ModuleStore"]

PRELUDE_DIR = Path(__file__).resolve().parent / "prelude"
"""Where the shipped vocabularies live (package data)."""

PRELUDES = ("msl", "msl18", "msl11", "tu", "cmd", "cmd02")
"""Import names that refer to shipped vocabularies rather than files."""

_PRELUDE_DISPLAY = "stp-prelude:"  # a URI scheme: a SARIF consumer tells it from a repository file
PRELUDE_DISPLAY = _PRELUDE_DISPLAY
"""How the shipped vocabularies' paths start in spans and module paths."""

# A literal such as 1e99999999 would take minutes to expand exactly; refuse it before parsing.
# So would a literal of thousands of digits (Python also refuses to convert those).
_HUGE_EXPONENT = re.compile(
    r"(?<![\w.])[0-9]+(?:\.[0-9]*)?(?:\([0-9]+\))?[eE][+-]?0*[1-9][0-9]{4,}|[0-9]{401,}")
_MAX_DIGITS = 400  # stp.lang.frontends.native.MAX_NUMBER_DIGITS (not imported here: it loads lark)


ModuleStore = dict[tuple[str, str, str], tuple[ir.Module, tuple[Diagnostic, ...]]]
"""Parsed modules shared between compilations: (display name, dialect, text) -> the
module and its parse diagnostics. A parse is a function of those three (a cmd02
``.plb``, which reads its ``.ply`` files, is never stored)."""


def prelude_path(name: str) -> Path:
    """The file of prelude ``name``."""
    return PRELUDE_DIR / f"{name}.stp"


def cache_dir() -> Path:
    """The cache folder (may not exist, may be unwritable)."""
    env = os.environ.get("STP_CACHE_DIR")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "stp"


@dataclass(slots=True)
class CompileResult:
    """The outcome of one compilation.

    ``modules`` are the lowered modules in dependency order (imports first, the
    root last); ``root`` is the root module exactly as its front end produced it
    (what ``--format stp`` prints); ``program`` links the lowered modules;
    ``sources`` maps each file name used in spans to its text, for rendering.
    """

    path: str
    dialect: str
    program: Program
    modules: tuple[ir.Module, ...] = ()
    root: ir.Module | None = None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    sources: dict[str, str] = field(default_factory=dict)
    _resolved: Any = field(default=None, repr=False, compare=False)

    @property
    def resolved(self) -> Resolved:
        """The resolved, typed IR (:mod:`stp.lang.ir.resolved`), built on first use.
        Only for a compilation without errors (``ValueError`` otherwise)."""
        if self._resolved is None:
            if not self.ok:
                raise ValueError(f"{self.path} has errors; it cannot be resolved")
            from stp.lang.ir.resolve import resolve

            self._resolved = resolve(self.program, self.modules[-1] if self.modules else None)
        out: Resolved = self._resolved
        return out

    @property
    def ok(self) -> bool:
        """No error diagnostics."""
        return not has_errors(self.diagnostics)

    @property
    def plays(self) -> tuple[ir.Play, ...]:
        """Every play of the program in declaration order, except the shipped
        vocabularies' own plays (``MSLDefault``; they are in ``program.plays``)."""
        shipped = {p.name for m in self.modules if m.path.startswith(PRELUDE_DISPLAY)
                   for p in m.of_type(ir.Play)}
        return tuple(p for p in self.program.plays.values() if p.name not in shipped)

    @property
    def own_plays(self) -> tuple[ir.Play, ...]:
        """The plays the compiled file itself declares (a ``.plb``: the plays it names),
        lowered; imported plays are left out."""
        if self.root is None or not self.modules:
            return ()
        return tuple(self.modules[-1].of_type(ir.Play))

    @property
    def tactics(self) -> tuple[ir.Tactic, ...]:
        """Every tactic of the program."""
        return tuple(self.program.tactics.values())

    @property
    def playbooks(self) -> tuple[ir.Playbook, ...]:
        """Every playbook of the program."""
        return tuple(self.program.playbooks.values())

    @property
    def vocabulary(self) -> dict[str, Any]:
        """The vocabulary declarations by name."""
        return dict(self.program.vocabulary)

    def play(self, name: str) -> ir.Play:
        """The play called ``name`` (``KeyError`` if none)."""
        return self.program.plays[name]

    def render_diagnostics(self) -> str:
        """The diagnostics as rustc-style text with source lines."""
        from stp.lang.render import render_all

        return render_all(self.diagnostics, self.sources)


def _diag(code: str, span: Span | None, message: str, *notes: str) -> Diagnostic:
    return Diagnostic(code, Severity.ERROR, span, message, check="loader", notes=tuple(notes))


class _Loader:
    def __init__(self, use_cache: bool, store: ModuleStore | None = None) -> None:
        self.use_cache = use_cache and os.environ.get("STP_NO_CACHE", "") in ("", "0")
        self.store = store
        self.diags: list[Diagnostic] = []
        self.sources: dict[str, str] = {}
        self.done: dict[str, ir.Module | None] = {}
        self.stack: list[tuple[str, str]] = []
        self.order: list[ir.Module] = []

    # -- front ends --------------------------------------------------------------------
    def parse(self, text: str, display: str, real: str | None, dialect: str) -> ir.Module | None:
        try:
            mod = importlib.import_module(FRONT_ENDS[dialect])
        except ImportError:
            self.diags.append(_diag("E005", Span.point(display, 1, 1),
                                    f"the `{dialect}` front end is not available in this installation"))
            return None
        huge = _HUGE_EXPONENT.search(text)
        if huge is not None:
            line = text.count("\n", 0, huge.start()) + 1
            col = huge.start() - (text.rfind("\n", 0, huge.start()) + 1) + 1
            self.diags.append(_diag("E124", Span(display, line, col, line, col + len(huge.group())),
                                    f"the number `{huge.group()[:40]}` is too large: its exponent "
                                    "has more than 4 digits" if "e" in huge.group().lower() else
                                    f"the number `{huge.group()[:20]}...` is too large: it has "
                                    f"{len(huge.group())} digits, and a literal may have at most "
                                    f"{_MAX_DIGITS} digits"))
            return None
        try:
            if dialect == "cmd02" and is_playbook_file(display, text):
                module, diags = mod.parse_playbook(text, display, self._reader(display, real))
            else:
                module, diags = mod.parse(text, display)
        except RecursionError:
            self.diags.append(_diag("E004", Span.point(display, 1, 1),
                                    "the input is nested too deeply to parse"))
            return None
        except Exception as exc:  # noqa: BLE001 - a front-end bug must not become a traceback
            self.diags.append(_internal(exc, display))
            return None
        self.diags.extend(diags)
        return module if isinstance(module, ir.Module) else None

    def _reader(self, display: str, real: str | None) -> Callable[[str], str | None]:
        base_real = os.path.dirname(real) if real else os.getcwd()
        base_disp = os.path.dirname(display)

        def read(name: str) -> str | None:
            path = os.path.join(base_real, f"{name}.ply")
            if not os.path.isfile(path):
                return None
            src, diags = read_source(path)
            disp = os.path.join(base_disp, f"{name}.ply")
            if src.text is None:
                self.diags.extend(diags)
                return None
            self.sources[disp] = src.text
            return src.text

        return read

    # -- cache -------------------------------------------------------------------------
    def cached_parse(self, text: str, display: str, real: str, dialect: str) -> ir.Module | None:
        if not self.use_cache:
            return self.parse(text, display, real, dialect)
        key = _cache_key(text, display, dialect)
        file = cache_dir() / f"prelude-{key}.json"
        try:
            with open(file, encoding="utf-8") as fh:
                data = json.load(fh)
            from stp.lang.ir._codec import decode_diagnostics, decode_module

            cached = decode_module(data["module"])
            self.diags.extend(decode_diagnostics(data["diagnostics"]))
            return cached
        except Exception:  # noqa: BLE001 - missing, unreadable or corrupt: parse again
            pass
        before = len(self.diags)
        module = self.parse(text, display, real, dialect)
        if module is not None:
            _write_cache(file, module, self.diags[before:])
        return module

    def shared_parse(self, text: str, display: str, real: str | None, dialect: str,
                     prelude: bool) -> ir.Module | None:
        """The module of one file, from the store when an earlier compilation parsed
        the same text under the same name (its diagnostics repeated)."""
        key = (display, dialect, text)
        store = self.store
        if store is not None and dialect == "cmd02" and is_playbook_file(display, text):
            store = None
        hit = store.get(key) if store is not None else None
        if hit is not None:
            self.diags.extend(hit[1])
            return hit[0]
        before = len(self.diags)
        if prelude and real is not None:
            module = self.cached_parse(text, display, real, dialect)
        else:
            module = self.parse(text, display, real, dialect)
        if store is not None and module is not None:
            store[key] = (module, tuple(self.diags[before:]))
        return module

    # -- imports -----------------------------------------------------------------------
    def load(self, text: str, display: str, real: str | None, dialect: str, prelude: bool) -> None:
        key = real or display
        self.stack.append((key, display))
        self.sources[display] = text
        module = self.shared_parse(text, display, real, dialect, prelude)
        self.done[key] = module
        if module is not None:
            for imp in module.of_type(ir.Import):
                self.follow(imp, display, real)
            self.order.append(module)
        self.stack.pop()

    def follow(self, imp: ir.Import, importer_display: str, importer_real: str | None) -> None:
        span = imp.span or Span.point(importer_display, 1, 1)
        target = _resolve(imp.path, importer_real)
        if target is None and imp.path in PRELUDES:
            self.diags.append(_diag("E020", span, f"the prelude `{imp.path}` is not installed",
                                    f"note: expected it at {prelude_path(imp.path)}"))
            return
        if target is None:
            base = Path(os.path.dirname(importer_real) if importer_real else os.getcwd())
            try:
                files = [p.stem for p in base.iterdir() if p.suffix in (".stp", ".tu", ".cmd", ".ply")]
            except OSError:
                files = []
            near = suggest(imp.path, list(PRELUDES) + files)
            self.diags.append(_diag("E020", span, f"cannot find the import `{imp.path}`",
                                    *((f"help: did you mean `{near}`?",) if near else ()),
                                    "note: an import is a prelude name "
                                    f"({', '.join(PRELUDES)}) or a path relative to the importing file"))
            return
        real, is_prelude = target
        if any(k == real for k, _ in self.stack):
            chain = [d for k, d in self.stack[[k for k, _ in self.stack].index(real):]]
            chain.append(chain[0])
            self.diags.append(_diag("E021", span, "import cycle: " + " -> ".join(chain),
                                    "help: move the shared declarations into a file both can import"))
            return
        if real in self.done:
            return
        display = _PRELUDE_DISPLAY + os.path.basename(real) if is_prelude else _display(
            real, importer_display, imp.path)
        src, diags = read_source(real)
        if src.text is None:
            self.diags.extend(diags)
            self.done[real] = None
            return
        self.load(src.text, display, real, detect(real, src.text), is_prelude)


def _display(real: str, importer_display: str, rel: str) -> str:
    if importer_display.startswith("<"):
        return os.path.relpath(real)
    joined = os.path.normpath(os.path.join(os.path.dirname(importer_display), rel))
    return joined if os.path.exists(joined) else os.path.relpath(real)


def _resolve(path: str, importer_real: str | None) -> tuple[str, bool] | None:
    if "/" not in path and "\\" not in path and not os.path.splitext(path)[1]:
        cand = prelude_path(path)
        if path in PRELUDES or cand.is_file():
            return (str(cand), True) if cand.is_file() else None
    base = os.path.dirname(importer_real) if importer_real else os.getcwd()
    cand_path = os.path.normpath(os.path.join(base, path))
    if os.path.isfile(cand_path):
        return os.path.realpath(cand_path), cand_path.startswith(str(PRELUDE_DIR))
    if not os.path.splitext(path)[1] and os.path.isfile(cand_path + ".stp"):
        return os.path.realpath(cand_path + ".stp"), cand_path.startswith(str(PRELUDE_DIR))
    return None


_KEY_FILES = ("frontends/native.py", "frontends/_syntax.py", "frontends/_fastlalr.py",
              "frontends/grammars/stp.lark", "ir/__init__.py", "ir/_codec.py")


def _cache_key(text: str, display: str, dialect: str) -> str:
    h = hashlib.sha256()
    h.update(f"{ir.IR_VERSION}\0{dialect}\0{display}\0".encode())
    here = Path(__file__).resolve().parent
    for name in _KEY_FILES:
        try:
            h.update((here / name).read_bytes())
        except OSError:
            h.update(b"-")
    h.update(text.encode("utf-8"))
    return h.hexdigest()[:32]


def _write_cache(file: Path, module: ir.Module, diags: list[Diagnostic]) -> None:
    import tempfile  # only when writing (it imports random)

    from stp.lang.ir._codec import encode_diagnostics, encode_module

    try:
        data = json.dumps({"module": encode_module(module), "diagnostics": encode_diagnostics(diags)})
        file.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=file.parent, prefix=".tmp-", suffix=".json")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(data)
        os.replace(tmp, file)
    except Exception:  # noqa: BLE001 - the cache is an optimisation only
        pass


def _internal(exc: BaseException, file: str) -> Diagnostic:
    return _diag("E009", Span.point(file, 1, 1),
                 f"internal compiler error: {type(exc).__name__}: {exc}",
                 "note: this is a bug in stp, not in your file; please report it with the input")


def _finish(ld: _Loader, path: str, dialect: str, root: ir.Module | None) -> CompileResult:
    result = CompileResult(path, dialect, Program(), diagnostics=ld.diags, sources=ld.sources,
                           root=root)
    modules = tuple(ld.order)
    if has_errors(ld.diags):
        result.program, _ = link(modules)
        result.modules = modules
        return result
    try:
        prog, diags = link(modules)
        ld.diags.extend(diags)
        ld.diags.extend(check_program(prog))
        from stp.lang.typecheck._exprs import BARE_INT_SETTING

        setting = prog.settings.get(BARE_INT_SETTING)
        target = setting.value.id if setting is not None and isinstance(setting.value, ir.Name) else None
        lowered = tuple(lower_module(m, target) for m in modules)
        result.program, _ = link(lowered)
        result.modules = lowered
    except RecursionError:
        ld.diags.append(_diag("E004", Span.point(path, 1, 1),
                              "the input is nested too deeply to check"))
    except Exception as exc:  # noqa: BLE001 - never a traceback for user input
        ld.diags.append(_internal(exc, path))
    return result


def _check_dialect(dialect: str) -> None:
    if dialect != "auto" and dialect not in DIALECTS:
        raise ValueError(f"unknown dialect {dialect!r}; expected auto or one of {', '.join(DIALECTS)}")


def parse_source(text: str, path: str = "<input>", dialect: str = "auto"
                 ) -> tuple[ir.Module | None, list[Diagnostic]]:
    """Parse one text with the front end of ``dialect`` (detected if ``auto``):
    no imports followed, no type checking. ``None`` if the front end gave up."""
    _check_dialect(dialect)
    d = detect(path, text) if dialect == "auto" else dialect
    ld = _Loader(use_cache=False)
    real = None if path.startswith("<") else os.path.realpath(path)
    module = ld.parse(text, path, real, d)
    return module, ld.diags


@contextmanager
def _no_gc() -> Iterator[None]:
    """Without the cyclic garbage collector: compiling makes many objects and no
    cycles, and the collector's passes over them took more than half the time of
    a large file."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def compile_text(text: str, path: str = "<input>", dialect: str = "auto", *,
                 use_cache: bool = True, store: ModuleStore | None = None) -> CompileResult:
    """Compile ``text`` as if read from ``path`` (used for spans, dialect detection
    and relative imports). Never raises on bad input; see ``diagnostics``.
    ``store``: modules parsed by earlier compilations, reused and added to."""
    with _no_gc():
        return _compile_text(text, path, dialect, use_cache, store)


def _compile_text(text: str, path: str, dialect: str, use_cache: bool,
                  store: ModuleStore | None = None) -> CompileResult:
    _check_dialect(dialect)
    d = detect(path, text) if dialect == "auto" else dialect
    ld = _Loader(use_cache, store)
    real = None if path.startswith("<") else os.path.realpath(path)
    ld.load(text, path, real, d, prelude=False)
    root = ld.order[-1] if ld.order and ld.done.get(real or path) is ld.order[-1] else None
    return _finish(ld, path, d, root)


def compile_file(path: str | os.PathLike[str], dialect: str = "auto", *,
                 use_cache: bool = True, store: ModuleStore | None = None) -> CompileResult:
    """Read and compile the file at ``path``; missing, unreadable and non-UTF-8
    files become diagnostics (``E002``, ``E001``), never exceptions. ``store``: as
    for :func:`compile_text`."""
    _check_dialect(dialect)
    p = os.fspath(path)
    src, diags = read_source(p)
    if src.text is None:
        sources: dict[str, str] = {}
        if any(d.code == "E001" for d in diags):
            # Show the offending line, with undecodable bytes replaced, under the message.
            try:
                with open(p, "rb") as fh:
                    sources[p] = fh.read().decode("utf-8", errors="replace")
            except OSError:
                pass
        return CompileResult(p, dialect, Program(), diagnostics=list(diags), sources=sources)
    return compile_text(src.text, p, dialect, use_cache=use_cache, store=store)


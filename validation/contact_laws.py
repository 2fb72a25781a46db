"""The closed-form tables of the shipped contact-law plugins, in one command.

    python -m ddaframe_validation.contact_laws [--law NAME ...] [--markdown FILE]

runs ``plugins/<name>/closed_forms.py`` of every plugin of this checkout that has one
(``table()``: quantity, value, reference, relative error, dt, observed order) and prints
each table as Markdown. Needs the repository's plugins/ folder (a source checkout, or run
from the repository root).
"""
from __future__ import annotations

import argparse
import importlib.util
import sys
import time
from pathlib import Path

def _plugins_folder() -> Path:
    """plugins/ beside this package's source folder (a checkout, an editable install), else
    in the working directory (a regular install run from the repository root)."""
    beside = Path(__file__).resolve().parents[1] / "plugins"
    return beside if beside.is_dir() else Path.cwd() / "plugins"


PLUGINS = _plugins_folder()


def plugin_tables(names=None) -> dict[str, tuple[list[dict], float]]:
    """{plugin: (rows, seconds)} of the plugins' closed_forms.py, in name order."""
    found = sorted(p.parent.name for p in PLUGINS.glob("*/closed_forms.py"))
    unknown = sorted(set(names or ()) - set(found))
    if unknown:
        raise SystemExit(f"--law: unknown plugin {unknown[0]!r}; allowed: {', '.join(found) or 'none found'}")
    out = {}
    for name in (names or found):
        spec = importlib.util.spec_from_file_location(f"closed_forms_{name}", PLUGINS / name / "closed_forms.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        t0 = time.perf_counter()
        rows = module.table()
        out[name] = (rows, time.perf_counter() - t0)
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--law", action="append", help="a plugin folder name (repeatable); default all")
    p.add_argument("--markdown", metavar="FILE", help="also write the tables to FILE")
    a = p.parse_args(argv)
    if not PLUGINS.is_dir():
        print(f"contact_laws: no plugins/ folder at {PLUGINS}; run from a source checkout", file=sys.stderr)
        return 2
    from ddaframe.testing import markdown_table
    parts = []
    for name, (rows, seconds) in plugin_tables(a.law).items():
        parts.append(f"## {name} ({seconds:.1f} s)\n\n{markdown_table(rows)}\n")
    text = "\n".join(parts)
    print(text)
    if a.markdown:
        Path(a.markdown).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

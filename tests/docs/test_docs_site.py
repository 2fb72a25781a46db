"""The documentation site (mkdocs.yml, docs/) builds without a warning and shows every page.

Needs mkdocs and pymdown-extensions, from the ``test`` extra (or ``docs``)."""
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]


def _nav_files(entry) -> list[str]:
    """The page files of a mkdocs nav (a list of pages, {title: page} or {title: [...]})."""
    if isinstance(entry, str):
        return [entry]
    if isinstance(entry, list):
        return [f for e in entry for f in _nav_files(e)]
    if isinstance(entry, dict):
        return [f for v in entry.values() for f in _nav_files(v)]
    return []


def _config() -> dict:
    return yaml.safe_load((ROOT / "mkdocs.yml").read_text())


def test_site_builds_strict_without_warnings(tmp_path):
    run = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
    )
    out = run.stdout + run.stderr
    assert run.returncode == 0, out
    assert "WARNING" not in out, out
    assert (tmp_path / "site" / "index.html").is_file()
    assert (tmp_path / "site" / "figures" / "performance.png").is_file()


def test_every_page_is_in_the_nav():
    config = _config()
    docs = ROOT / config.get("docs_dir", "docs")
    pages = sorted(p.relative_to(docs).as_posix() for p in docs.rglob("*.md"))
    nav = _nav_files(config["nav"])
    assert len(nav) == len(set(nav)), f"a page is in the nav twice: {nav}"
    orphans = [p for p in pages if p not in nav]
    assert not orphans, f"docs pages missing from the nav in mkdocs.yml: {orphans}"
    missing = [p for p in nav if not (docs / p).is_file()]
    assert not missing, f"nav entries without a page in docs/: {missing}"

"""python -m ddaframe_validation.contact_laws: the shipped plugins' closed-form tables in one
command (validation/contact_laws.py)."""
import pytest

from ddaframe_validation import contact_laws


def test_it_prints_a_plugins_table(capsys, tmp_path):
    assert contact_laws.main(["--law", "parallel_bond", "--markdown", str(tmp_path / "t.md")]) == 0
    out = capsys.readouterr().out
    assert out.startswith("## parallel_bond (") and "| quantity | value | reference | error |" in out
    assert (tmp_path / "t.md").read_text().strip() == out.strip()


def test_an_unknown_plugin_is_a_one_line_error():
    with pytest.raises(SystemExit, match="--law: unknown plugin 'nope'; allowed: hertz_mindlin, parallel_bond"):
        contact_laws.main(["--law", "nope"])

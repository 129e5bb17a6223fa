"""README tables are written between markers, never by hand (pdt_real.readme)."""

import pytest
from pdt_real.readme import replace_block


def test_block_between_markers_is_replaced_and_the_rest_kept(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("intro\n<!-- real:begin -->\nold\n<!-- real:end -->\noutro\n")
    replace_block(readme, "real", "| a |\n|---|\n| 1 |\n")
    assert readme.read_text() == ("intro\n<!-- real:begin -->\n| a |\n|---|\n| 1 |\n"
                                  "<!-- real:end -->\noutro\n")


def test_missing_markers_are_an_error(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("no markers\n")
    with pytest.raises(SystemExit, match="markers"):
        replace_block(readme, "real", "x")

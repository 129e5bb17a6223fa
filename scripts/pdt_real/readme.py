"""Writes a generated table into README.md between `<!-- TAG:begin -->` and `<!-- TAG:end -->`,
so that no figure in the README is typed by hand.

    python -m pdt_real.readme README.md TAG FILE [--until TEXT]

--until keeps FILE's text only up to the first occurrence of TEXT.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def replace_block(readme: Path, tag: str, body: str) -> None:
    text = readme.read_text()
    begin, end = f"<!-- {tag}:begin -->", f"<!-- {tag}:end -->"
    if begin not in text or end not in text:
        raise SystemExit(f"{readme}: no {begin} ... {end} markers")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    readme.write_text(f"{head}{begin}\n{body.strip()}\n{end}{tail}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="pdt_real.readme", description=__doc__.split("\n\n")[0])
    p.add_argument("readme", type=Path)
    p.add_argument("tag")
    p.add_argument("file", type=Path)
    p.add_argument("--until", default=None, help="keep FILE only up to this text")
    opt = p.parse_args(argv)
    body = opt.file.read_text()
    if opt.until:
        body = body.split(opt.until, 1)[0]
    replace_block(opt.readme, opt.tag, body)
    return 0


if __name__ == "__main__":
    sys.exit(main())

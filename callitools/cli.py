"""The ``callitools`` command line: thin wrappers over the package's functions.

Every failure a user can cause prints one line, ``callitools: error: ...``,
and exits with status 2; nothing the user gave is overwritten without --force.
"""
from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from . import __version__


def _progress(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


# ---------------------------------------------------------------- figures (all chapters)
def _cmd_figures(args: argparse.Namespace) -> int:
    from .figures import generate

    written = generate(args.out, args.only or None, progress=lambda n: _progress(f"  drawing {n}"))
    print(f"wrote {len(written)} figures to {args.out}/")
    return 0


# ---------------------------------------------------------------- extract (chapter 3)
def _cmd_extract(args: argparse.Namespace) -> int:
    raise NotImplementedError("extract")


# ---------------------------------------------------------------- demo / draw / learn (chapters 4-5)
def _cmd_demo(args: argparse.Namespace) -> int:
    raise NotImplementedError("demo")


def _cmd_draw(args: argparse.Namespace) -> int:
    raise NotImplementedError("draw")


def _cmd_learn(args: argparse.Namespace) -> int:
    raise NotImplementedError("learn")


# ---------------------------------------------------------------- animate (robot, chapter 5)
def _cmd_animate(args: argparse.Namespace) -> int:
    raise NotImplementedError("animate")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="callitools",
        description="Robotic calligraphy from character images (reproduces the 2015 Dortmund thesis).",
    )
    p.add_argument("--version", action="version", version=f"callitools {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    s = sub.add_parser("figures", help="regenerate the thesis figures")
    s.add_argument("--out", default="figures", help="output folder (default: figures)")
    s.add_argument("--only", nargs="+", metavar="NAME", help="only these figures")
    s.set_defaults(func=_cmd_figures)

    s = sub.add_parser("extract", help="extract the strokes of a character image")
    s.add_argument("image", help="character image (PNG, JPEG, ...)")
    s.add_argument("--method", choices=["default", "thesis"], default="default")
    s.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    s.add_argument("--json", metavar="OUT", help="write the strokes as JSON")
    s.add_argument("--plot", metavar="OUT.png", help="draw the strokes over the image")
    s.add_argument("--force", action="store_true", help="replace existing output files")
    s.set_defaults(func=_cmd_extract)

    s = sub.add_parser("demo", help="the whole pipeline on a bundled Korean character")
    s.add_argument("--out", default="callitools-demo", help="output folder (default: ./callitools-demo)")
    s.add_argument("--iterations", type=int, default=7, help="learning iterations (default 7)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--force", action="store_true", help="write into a folder callitools did not make")
    s.set_defaults(func=_cmd_demo)

    s = sub.add_parser("draw", help="redraw a character from its strokes with a brush model")
    s.add_argument("image")
    s.add_argument("--out", default=None, help="output PNG (default: <image>-drawn.png)")
    s.add_argument("--brush", default="droplet", help="brush model (default droplet)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--force", action="store_true")
    s.set_defaults(func=_cmd_draw)

    s = sub.add_parser("learn", help="improve the drawing of a character by reinforcement learning")
    s.add_argument("image")
    s.add_argument("--iterations", type=int, default=7)
    s.add_argument("--out", default=None, help="output folder (default: <image>-learned)")
    s.add_argument("--brush", default="droplet")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--force", action="store_true")
    s.set_defaults(func=_cmd_learn)

    s = sub.add_parser("animate", help="a KUKA arm writes the character: static HTML animation")
    s.add_argument("image")
    s.add_argument("--html", required=True, metavar="OUT.html")
    s.add_argument("--robot", default="kuka_lwr4")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--force", action="store_true")
    s.set_defaults(func=_cmd_animate)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``callitools`` console script."""
    from .errors import CallitoolsError

    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    try:
        return int(args.func(args) or 0)
    except (CallitoolsError, ValueError, OSError) as exc:
        print(f"callitools: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("callitools: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

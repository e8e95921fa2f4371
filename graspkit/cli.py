"""The ``graspkit`` command: ``graspkit parse|match|plan|scrape|kb ...``.

Each subcommand lives in its own module, which provides ``add_arguments(parser)`` and
``run(args) -> int``; this file only wires them together, so a stage's CLI sits next to it.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .exceptions import GraspkitError

#: subcommand -> (module, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "parse": ("graspkit.parse.command", "parse an object description into features"),
    "match": ("graspkit.acquire_command", "recall the most similar knowledge-base objects"),
    "plan": ("graspkit.plan_command", "description -> features -> object -> grasp class -> joint angles"),
    "scrape": ("graspkit.scrape_command", "extract object facts from retailer product pages"),
    "kb": ("graspkit.kb_command", "knowledge-base maintenance (kb add)"),
}


def whole_number(minimum: int, what: str):
    """An argparse ``type`` for a whole number >= ``minimum``; ``what`` names the value in the
    error ("seeds", "-k")."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{value} is too small: {what} must be whole numbers >= {minimum}")
        return value

    return parse


def build_parser(only: str | None = None, *, lazy: bool = False) -> argparse.ArgumentParser:
    """The whole command line. ``lazy``: import only the module of the command ``only`` (None:
    none), so that ``graspkit --help`` or ``graspkit kb ...`` does not pay for the parser's
    nltk (about 2 s); the other commands are listed all the same."""
    from . import __version__

    parser = argparse.ArgumentParser(prog="graspkit", description="Knowledge-augmented dexterous grasping for the AR10 hand: "
                                     "one subcommand per stage of the pipeline.")
    parser.add_argument("--version", action="version", version=f"graspkit {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, (module_name, help_text) in COMMANDS.items():
        if lazy and name != only:
            sub.add_parser(name, help=help_text, description=help_text)
            continue
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name and module_name.startswith(exc.name):
                continue  # stage not built yet
            raise
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    sub.metavar = "{" + ",".join(sub.choices) + "}"  # "required: command" would name an internal dest
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    command = next((a for a in argv if not a.startswith("-")), None)  # the top level takes no values
    args = build_parser(command, lazy=True).parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except GraspkitError as exc:
        print(f"graspkit {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())

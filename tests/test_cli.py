import subprocess
import sys

from graspkit.cli import COMMANDS, build_parser


def test_help_lists_the_built_commands():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert set(sub.choices) <= set(COMMANDS)
    assert sub.choices, "no subcommand could be imported"


def test_python_dash_m_works():
    out = subprocess.run([sys.executable, "-m", "graspkit", "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and "graspkit" in out.stdout


def test_version_and_a_missing_subcommand():
    from graspkit import __version__

    out = subprocess.run([sys.executable, "-m", "graspkit", "--version"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == f"graspkit {__version__}"
    out = subprocess.run([sys.executable, "-m", "graspkit"], capture_output=True, text=True)
    assert out.returncode == 2 and "{parse,match,plan,scrape,kb}" in out.stderr



def test_the_top_level_help_imports_no_command():
    """`graspkit --help` lists the commands without importing them (the parser's nltk alone
    takes about 2 s); a command imports only its own module."""
    code = ("import sys\nfrom graspkit.cli import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "print('nltk' in sys.modules, 'graspkit.plan' in sys.modules, 'graspkit.kb_command' in sys.modules)")
    top = subprocess.run([sys.executable, "-c", code, "--help"], capture_output=True, text=True)
    assert top.returncode == 0 and "{parse,match,plan,scrape,kb}" in top.stdout
    assert top.stdout.split()[-3:] == ["False", "False", "False"]
    kb = subprocess.run([sys.executable, "-c", code, "kb", "--help"], capture_output=True, text=True)
    assert kb.stdout.split()[-3:] == ["False", "False", "True"]

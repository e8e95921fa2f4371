"""Execute the ordered notebooks with papermill (used by the tests and by ``make reproduce``).

    python -m graspkit.runner --full            # every notebook, QUICK=False, into figures/
    python -m graspkit.runner 01_knowledge_base  # one notebook, QUICK=True, into build/figures/

QUICK runs never write figures/: its numbers are the README's (`graspkit.report`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .paths import FIGURES_DIR, REPO_ROOT

NOTEBOOK_DIR = REPO_ROOT / "notebooks"
BUILD_DIR = REPO_ROOT / "build" / "notebooks"
QUICK_FIGURES_DIR = REPO_ROOT / "build" / "figures"
KERNEL_NAME = "graspkit"
CELL_TIMEOUT_S = 900
#: A full run's longest cell (notebook 07's class census) takes 12-17 min on a 2-core machine.
FULL_CELL_TIMEOUT_S = 2400


def notebooks() -> list[Path]:
    """The ordered notebooks ``notebooks/NN_*.ipynb``."""
    return sorted(NOTEBOOK_DIR.glob("[0-9][0-9]_*.ipynb"))


def run_notebook(path: Path, *, quick: bool, figures_dir: Path = FIGURES_DIR,
                 out_dir: Path = BUILD_DIR, timeout_s: int = CELL_TIMEOUT_S) -> Path:
    """Run one notebook; the executed copy goes to ``out_dir`` (kept even when a cell fails)."""
    import papermill

    out_dir.mkdir(parents=True, exist_ok=True)
    figures_dir.mkdir(parents=True, exist_ok=True)
    out = out_dir / path.name
    papermill.execute_notebook(
        str(path), str(out),
        parameters={"QUICK": quick, "FIGURES_DIR": str(figures_dir)},
        kernel_name=KERNEL_NAME, cwd=str(REPO_ROOT), execution_timeout=timeout_s,
        progress_bar=False, log_output=False,
    )
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", help="notebook stems (default: all)")
    ap.add_argument("--full", action="store_true", help="QUICK=False (the real numbers)")
    args = ap.parse_args(argv)
    chosen = [p for p in notebooks() if not args.names or p.stem in args.names]
    if not chosen:
        print("no notebook matches", file=sys.stderr)
        return 1
    for path in chosen:
        print(f"running {path.name} (QUICK={not args.full})", flush=True)
        run_notebook(path, quick=not args.full, figures_dir=FIGURES_DIR if args.full else QUICK_FIGURES_DIR,
                     timeout_s=FULL_CELL_TIMEOUT_S if args.full else CELL_TIMEOUT_S)
    return 0


if __name__ == "__main__":
    sys.exit(main())

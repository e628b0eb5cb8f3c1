"""``python -m thesis_lib COMMAND ...``: the project's command line.

Each command lives in the module that owns the concept; this file only maps names to modules,
so ``--help`` stays fast and importing one command never pulls in another's dependencies.
"""

from __future__ import annotations

import argparse
import importlib
import sys

#: command -> (module with ``configure(parser)`` and ``run(args) -> int``, one-line help)
COMMANDS = {
    "inspect": ("thesis_lib.data.inspect", "describe one data file as JSON (exit 2 on a malformed file)"),
    "represent": ("thesis_lib.representations.cli", "write one representation of one data file as PNG"),
    "benchmark": ("thesis_lib.benchmark", "time representations / data pipelines and print JSON"),
    "evaluate": ("thesis_lib.metrics.cli", "evaluate predictions or trajectories and print JSON"),
    "regenerate": ("thesis_lib.regenerate", "execute the notebooks of a profile with papermill"),
    "compare": ("thesis_lib.thesis.compare", "compare regenerated tables with the thesis and write REPORT.md"),
    "segment": ("thesis_lib.segment", "write the predicted action segments of one PKU-MMD skeleton file"),
    "ablate": ("thesis_lib.experiments.fused_scaling", "run an ablation that explains a gap to the thesis"),
}


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(
        prog="python -m thesis_lib",
        description="Reproducible study of Memmesheimer (2022). Commands:\n"
        + "\n".join(f"  {name:<11} {help_}" for name, (_, help_) in COMMANDS.items()),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("command", choices=sorted(COMMANDS), help="see the list above")
    if not argv or argv[0] in ("-h", "--help") or argv[0] not in COMMANDS:
        parser.parse_args(argv[:1] or ["--help"])
        return 2
    name = argv[0]
    module_name, help_ = COMMANDS[name]
    module = importlib.import_module(module_name)
    sub = argparse.ArgumentParser(prog=f"python -m thesis_lib {name}", description=help_)
    module.configure(sub)
    args = sub.parse_args(argv[1:])
    return int(module.run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""`cmake --install` of the build tree into a fresh prefix: the program runs from there and
the man page, the examples and the docs are where docs/cli.md says ("Installing").

usage: install_tree.py CMAKE BUILD_DIR
"""
import pathlib
import subprocess
import sys
import tempfile


def main() -> int:
    cmake, build = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory(prefix="pendular-install-") as tmp:
        prefix = pathlib.Path(tmp) / "prefix"
        subprocess.run([cmake, "--install", build, "--prefix", str(prefix)], check=True,
                       stdout=subprocess.DEVNULL)
        expected = [
            "bin/pendular",
            "share/man/man1/pendular.1",
            "share/pendular/examples/stokes-cradle-ss-3000cp.toml",
            "share/pendular/examples/scenarios/wet-column-collapse.toml",
            "share/doc/pendular/cli.md",
            "share/doc/pendular/scenarios/column-collapse.md",
            "share/doc/pendular/img/fig4.png",
            "share/doc/pendular/README.md",
        ]
        missing = [p for p in expected if not (prefix / p).is_file()]
        if missing:
            print("missing after install:", ", ".join(missing))
            return 1
        if (prefix / "share/doc/pendular/man").exists():
            print("the man page's folder was copied into the docs")
            return 1
        # The installed program runs on its own, away from the source and build trees.
        example = prefix / "share/pendular/examples/stokes-cradle-ss-3000cp.toml"
        run = subprocess.run([str(prefix / "bin/pendular"), "check", str(example)], cwd=tmp,
                             capture_output=True, text=True)
        if run.returncode != 0 or "ok" not in run.stdout + run.stderr:
            print("the installed pendular failed:", run.returncode, run.stdout, run.stderr)
            return 1
    print("install tree complete")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Every benchmark command the docs quote selects at least one benchmark of the binary it names.

    check_bench_commands.py SOURCE_DIR BENCH_EXE... [--optional NAME...]

Reads README.md, docs/*.md and the comments of bench/**/*.cpp, finds each `NAME_bench ... --benchmark_filter=F`
(F bare or in single or double quotes, on the command's line or its backslash-continued lines), and runs
`NAME_bench --benchmark_list_tests --benchmark_filter=F`. Fails on a filter that selects nothing (a renamed
benchmark, or a name a formatter spaced out) and on a benchmark the docs name that is not built, unless it is
listed after --optional (a peer whose package is missing)."""
import pathlib
import re
import subprocess
import sys

COMMAND = re.compile(r"\b([a-z_]+_bench)\b((?:[^\n`]|\\\n)*?)--benchmark_filter=('[^']*'|\"[^\"]*\"|[^\s`|)]+)")


def quoted_commands(source):
    files = [source / "README.md", *sorted((source / "docs").glob("*.md")), *sorted((source / "bench").rglob("*.cpp"))]
    for path in files:
        text = path.read_text()
        if path.suffix == ".cpp":  # the comments only; "// " continuation lines joined as one text
            comments = [line for line in text.splitlines() if line.lstrip().startswith("//")]
            text = "\n".join(re.sub(r"^\s*// ?", "", line) for line in comments)
        for match in COMMAND.finditer(text):
            name, pattern = match.group(1), match.group(3)
            if pattern[0] in "'\"":
                pattern = pattern[1:-1]
            yield path.relative_to(source), name, pattern


def main():
    args = sys.argv[1:]
    optional = set(args[args.index("--optional") + 1:]) if "--optional" in args else set()
    if "--optional" in args:
        args = args[:args.index("--optional")]
    source, executables = pathlib.Path(args[0]), [pathlib.Path(a) for a in args[1:]]
    built = {exe.name: exe for exe in executables}
    failures, checked = [], 0
    for where, name, pattern in quoted_commands(source):
        if name not in built:
            if name not in optional:
                failures.append(f"{where}: names {name}, which is not a benchmark of this build")
            continue
        listed = subprocess.run([str(built[name]), "--benchmark_list_tests=true", f"--benchmark_filter={pattern}"],
                                capture_output=True, text=True, timeout=120)
        checked += 1
        if listed.returncode != 0 or "Failed to match any benchmarks" in listed.stderr + listed.stdout:
            failures.append(f"{where}: {name} --benchmark_filter='{pattern}' selects no benchmark")
    print(f"{checked} quoted benchmark commands checked")
    if failures:
        print("\n".join(failures))
        sys.exit(1)
    if checked == 0:
        print("no benchmark command found in the docs: the pattern no longer matches how they are quoted")
        sys.exit(1)


if __name__ == "__main__":
    main()

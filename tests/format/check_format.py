#!/usr/bin/env python3
"""The house format: every C++ file of the project formatted as .clang-format says (Debian's clang-format 14),
and no line of a C++ or CMake file over 120 characters (clang-format cannot break a long string literal or a URL,
so the limit is checked on its own).

    check_format.py CLANG_FORMAT SOURCE_DIR

Fails listing every file that differs (run `clang-format -i FILE` on it) and every long line as FILE:LINE."""
import pathlib
import subprocess
import sys

CPP_FOLDERS = ("apps", "bench", "examples", "fuzz", "include", "python", "ros", "src", "tests")
CPP_SUFFIXES = (".cpp", ".hpp", ".h")
LINE_LIMIT = 120


def main():
    clang_format, source = sys.argv[1], pathlib.Path(sys.argv[2])
    files = sorted(p for folder in CPP_FOLDERS for p in (source / folder).rglob("*")
                   if p.suffix in CPP_SUFFIXES and p.is_file())
    assert files, f"no C++ files under {source}"
    unformatted = []
    for path in files:
        formatted = subprocess.run([clang_format, "--style=file", f"--assume-filename={path}"],
                                   input=path.read_bytes(), capture_output=True, check=True).stdout
        if formatted != path.read_bytes():
            unformatted.append(path.relative_to(source))
    cmake = [p for p in [source / "CMakeLists.txt", *sorted(source.glob("cmake/*.cmake"))]
             + [p for folder in CPP_FOLDERS for p in sorted((source / folder).rglob("CMakeLists.txt"))] if p.is_file()]
    long_lines = [f"{p.relative_to(source)}:{i}" for p in files + cmake
                  for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1) if len(line) > LINE_LIMIT]
    for path in unformatted:
        print(f"not formatted: {path} (clang-format -i {path})")
    for where in long_lines:
        print(f"line over {LINE_LIMIT} characters: {where}")
    print(f"{len(files)} C++ files checked: {len(unformatted)} not formatted, {len(long_lines)} long lines")
    return 1 if unformatted or long_lines else 0


if __name__ == "__main__":
    sys.exit(main())

"""Reading what `holotrack run` and `holotrack sweep` wrote (docs/outputs.md) into plain Python/NumPy values.

Tolerant by design: a missing file or column is simply absent from the result, and the figure code plots what
is there. Numbers are parsed with float(), which reads the CSV's %.17g text back to the same double, so the
values embedded in the page equal the files exactly.

The page needs only the text of a few columns (Directory(keep=...)): then nothing is parsed and NumPy, which
the figures need (report_figures.py), is not even imported.
"""
import csv
import json
import os


def write_atomically(path, data):
    """bytes to path.tmp, renamed over path."""
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


class ReportInputError(Exception):
    """A file of the directory cannot be read; the message names the file, line and what was expected."""


def read_csv(path):
    """Header and rows (lists of strings) of a CSV file; raises ReportInputError on a ragged row."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise ReportInputError(f"{path}:1: expected a header line, got an empty file")
        rows = []
        for line_number, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                raise ReportInputError(
                    f"{path}:{line_number}: expected {len(header)} fields as in the header, got {len(row)}")
            rows.append(row)
    return header, rows


def number(text):
    """float of a CSV field; None for an empty field or text that is not a number."""
    if text == "":
        return None
    try:
        return float(text)
    except ValueError:
        return None


class Texts(list):
    """A text column of a log (status)."""


class Log:
    """One log.csv: numeric columns as float arrays, text columns (status) as Texts. With keep (a predicate on
    column names) only the text of those columns, in texts, and no columns."""

    def __init__(self, path, keep=None):
        header, rows = read_csv(path)
        self.path = path
        self.rows = len(rows)
        self.columns = {}
        self.texts = {}
        if keep is not None:
            self.texts = {name: [row[j] for row in rows] for j, name in enumerate(header) if keep(name)}
            return
        import numpy as np

        for j, name in enumerate(header):
            texts = [row[j] for row in rows]
            values = [number(t) for t in texts]
            if all(v is not None for v in values):
                self.columns[name] = np.array(values, dtype=float)
            else:
                self.columns[name] = Texts(texts)

    def has(self, *names):
        return all(n in self.columns and not isinstance(self.columns[n], Texts) for n in names)

    def __getitem__(self, name):
        return self.columns[name]

    def indexed(self, prefix):
        """The columns prefix1, prefix2, ... that are present, in order (e.g. theta_ -> theta_1..theta_n)."""
        out = []
        i = 1
        while self.has(f"{prefix}{i}"):
            out.append(self.columns[f"{prefix}{i}"])
            i += 1
        return out

    def suffixed(self, suffixes):
        """Names of numeric columns ending in one of the suffixes, in file order."""
        return [n for n, v in self.columns.items() if not isinstance(v, Texts) and n.endswith(tuple(suffixes))]


class Method:
    """One method block of a run: its summary.json entry (may be {}) and its log (may be None)."""

    def __init__(self, label, entry, log):
        self.label = label
        self.entry = entry
        self.log = log
        self.kind = entry.get("kind", "")


class SweepRun:
    """One row of sweep.csv (or pareto.csv): numbers as floats, text fields as text."""

    def __init__(self, header, row, index):
        self.index = index
        self.fields = {}
        for name, text in zip(header, row):
            value = number(text)
            self.fields[name] = value if value is not None or text == "" else text
        self.label = self.fields.get("label") or ""
        self.kind = self.fields.get("kind") or ""

    def get(self, name):
        return self.fields.get(name)

    def weights_text(self):
        """The run's weights as the CLI prints them: alpha=0.3, k_b=5 k_r=10, alpha_b=1 alpha_r=0."""
        names = {"sqp": ["alpha"], "kc": ["k_b", "k_r"], "qp": ["alpha_b", "alpha_r"]}.get(self.kind)
        if names is None:
            names = [n for n in ("alpha", "k_b", "k_r", "alpha_b", "alpha_r") if self.get(n) is not None]
        return " ".join(f"{n}={self.get(n):g}" for n in names if isinstance(self.get(n), float))

    def key(self):
        """What identifies a run of a sweep: its block and weights."""
        return (self.label,) + tuple(self.get(n) for n in ("alpha", "k_b", "k_r", "alpha_b", "alpha_r"))


class Sweep:
    def __init__(self, runs, pareto, pareto_header, kept=None):
        """kept: per run, the folder of its kept log (DIR/runs/index.json of sweep --keep-logs) or None; None
        without the index."""
        self.runs = runs
        self.kept = kept
        self.pareto = pareto
        self.pareto_header = pareto_header
        keys = {}
        for r in runs:
            keys.setdefault(r.key(), []).append(r.index)
        # A run is in the Pareto set when its (block, weights) appear in pareto.csv.
        self.in_pareto = set()
        for p in pareto:
            for i in keys.get(p.key(), []):
                self.in_pareto.add(i)


class ManipulabilityMap:
    """map.csv of `holotrack map`: two joint axes and an index per column over the N x N grid (x slowest)."""

    def __init__(self, path):
        header, rows = read_csv(path)
        if len(header) < 3 or not header[0].startswith("theta_") or not header[1].startswith("theta_"):
            raise ReportInputError(f"{path}:1: expected theta_<i>_rad,theta_<j>_rad,<index>..., got {','.join(header)}")
        try:
            values = [[float(v) for v in row] for row in rows]
        except ValueError as e:
            raise ReportInputError(f"{path}: expected numbers: {e}")
        self.x_name, self.y_name, self.indexes = header[0], header[1], header[2:]
        self.x = sorted({r[0] for r in values})
        self.y = sorted({r[1] for r in values})
        if len(self.x) * len(self.y) != len(values):
            raise ReportInputError(f"{path}: expected a full grid of {len(self.x)} x {len(self.y)} points, got {len(values)}")
        self.grid = {name: [[0.0] * len(self.x) for _ in self.y] for name in self.indexes}
        xi = {v: i for i, v in enumerate(self.x)}
        yi = {v: j for j, v in enumerate(self.y)}
        for r in values:
            for k, name in enumerate(self.indexes):
                self.grid[name][yi[r[1]]][xi[r[0]]] = r[2 + k]


def read_kept_index(directory, rows):
    """DIR/runs/index.json (holotrack sweep --keep-logs): the folder of each sweep.csv row whose log.csv and
    summary.json are there, else None; None when there is no index."""
    path = os.path.join(directory, "runs", "index.json")
    if not os.path.isfile(path):
        return None
    try:
        with open(path) as f:
            folders = json.load(f).get("runs")
    except json.JSONDecodeError as e:
        raise ReportInputError(f"{path}:{e.lineno}: expected JSON: {e.msg}")
    if not isinstance(folders, list) or len(folders) != rows:
        raise ReportInputError(f"{path}: expected \"runs\": one folder per row of sweep.csv ({rows}), got "
                               f"{len(folders) if isinstance(folders, list) else folders!r}")

    def kept(folder):
        where = os.path.join(directory, folder) if isinstance(folder, str) else None
        return folder if where and all(os.path.isfile(os.path.join(where, name))
                                       for name in ("log.csv", "summary.json")) else None
    return [kept(f) for f in folders]


class Directory:
    """Everything of one output directory."""

    def __init__(self, directory, keep=None):
        """keep: read only these log columns' text (Log)."""
        self.directory = directory
        self.summary = None
        self.methods = []
        self.sweep = None
        self.map = None
        map_path = os.path.join(directory, "map.csv")
        if os.path.isfile(map_path):
            self.map = ManipulabilityMap(map_path)
        summary_path = os.path.join(directory, "summary.json")
        if os.path.isfile(summary_path):
            try:
                with open(summary_path) as f:
                    self.summary = json.load(f)
            except json.JSONDecodeError as e:
                raise ReportInputError(f"{summary_path}:{e.lineno}: expected JSON: {e.msg}")
            for entry in self.summary.get("methods", []):
                label = entry.get("label", "")
                log_path = os.path.join(directory, entry.get("log", os.path.join(label, "log.csv")))
                log = Log(log_path, keep) if os.path.isfile(log_path) else None
                self.methods.append(Method(label, entry, log))
        else:  # logs without a summary: every DIR/<label>/log.csv
            for label in sorted(os.listdir(directory)):
                log_path = os.path.join(directory, label, "log.csv")
                if os.path.isfile(log_path):
                    self.methods.append(Method(label, {}, Log(log_path, keep)))
        sweep_path = os.path.join(directory, "sweep.csv")
        if os.path.isfile(sweep_path):
            header, rows = read_csv(sweep_path)
            runs = [SweepRun(header, row, i) for i, row in enumerate(rows)]
            pareto, pareto_header = [], []
            pareto_path = os.path.join(directory, "pareto.csv")
            if os.path.isfile(pareto_path):
                pareto_header, prow = read_csv(pareto_path)
                pareto = [SweepRun(pareto_header, row, i) for i, row in enumerate(prow)]
            self.sweep = Sweep(runs, pareto, pareto_header, read_kept_index(directory, len(runs)))

    def robot(self):
        return (self.summary or {}).get("robot", {})

    def logged_methods(self):
        return [m for m in self.methods if m.log is not None and m.log.rows > 0]
